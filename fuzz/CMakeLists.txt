# libFuzzer targets (clang only): cmake -DMD2_FUZZ=ON -DMD2_SANITIZE=address,undefined with
# CXX=clang++; `make fuzz` does that in build-fuzz/ and runs each target for FUZZ_SECONDS.
foreach(target md2 image clips pak gltf)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE md2core)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The OpenImageIO module's decoding (tools/imageio), with OpenImageIO linked in.
add_executable(fuzz_oiio fuzz_oiio.cpp ${PROJECT_SOURCE_DIR}/tools/imageio/oiio_decode.cpp ${PROJECT_SOURCE_DIR}/tools/imageio/exr_header.cpp)
target_include_directories(fuzz_oiio PRIVATE ${PROJECT_SOURCE_DIR}/tools/imageio)
target_link_libraries(fuzz_oiio PRIVATE md2gif PkgConfig::OIIO)
target_compile_options(fuzz_oiio PRIVATE -Wno-conversion -Wno-shadow -Wno-pedantic -Wno-deprecated-declarations)
target_link_options(fuzz_oiio PRIVATE -fsanitize=fuzzer)
add_executable(md2-fuzz-seeds make_seeds.cpp make_oiio_seeds.cpp)
target_link_libraries(md2-fuzz-seeds PRIVATE md2core PkgConfig::OIIO)
set_source_files_properties(make_oiio_seeds.cpp PROPERTIES COMPILE_OPTIONS "-Wno-conversion;-Wno-shadow;-Wno-pedantic;-Wno-deprecated-declarations")
