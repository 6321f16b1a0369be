# libFuzzer targets (clang only): cmake -DMD2_FUZZ=ON -DMD2_SANITIZE=address,undefined with
# CXX=clang++; `make fuzz` does that in build-fuzz/ and runs each target for FUZZ_SECONDS.
foreach(target md2 image clips pak)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE md2core)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(md2-fuzz-seeds make_seeds.cpp)
target_link_libraries(md2-fuzz-seeds PRIVATE md2core)
