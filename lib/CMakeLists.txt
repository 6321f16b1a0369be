# The core (decode, validate, encode, expand, clips, sample) needs the standard library and
# GLM alone. image.cpp is the one file that uses stb; the gltf*.cpp stage files the ones that use
# tinygltf (gltf.cpp alone compiles it);
# render.cpp the one that uses EGL and GL (through libepoxy, which loads libEGL only when used).
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

add_library(md2core STATIC
  src/bake.cpp
  src/clips.cpp
  src/decode.cpp
  src/diagnostics.cpp
  src/draco.cpp
  src/encode.cpp
  src/engines.cpp
  src/expand.cpp
  src/gltf.cpp
  src/gltf_animation.cpp
  src/gltf_buffer.cpp
  src/gltf_geometry.cpp
  src/gltf_materials.cpp
  src/gltf_primitive.cpp
  src/image.cpp
  src/normals.cpp
  src/obj.cpp
  src/pak.cpp
  src/pcx.cpp
  src/pcx_palette.cpp
  src/render.cpp
  src/sample.cpp
)
target_include_directories(md2core PUBLIC include PRIVATE src)
target_link_libraries(md2core PUBLIC glm::glm PRIVATE PkgConfig::STB PkgConfig::EPOXY nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer draco::draco)
# tinygltf is compiled into gltf.cpp (writer only, image code off; the other gltf_*.cpp files
# include its header through gltf_internal.hpp) rather than linked from
# libtinygltf.so, so no other library's copy of its symbols (libdraco exports one) can be
# picked up at link time.
# Draco's headers do not build cleanly under the project's warnings.
set_source_files_properties(src/draco.cpp PROPERTIES COMPILE_OPTIONS "-Wno-conversion;-Wno-shadow;-Wno-pedantic;-Wno-unused-parameter;-Wno-extra;-Wno-sign-conversion;-Wno-old-style-cast;-Wno-useless-cast")
set_source_files_properties(src/gltf.cpp src/gltf_animation.cpp src/gltf_buffer.cpp src/gltf_geometry.cpp
  src/gltf_materials.cpp src/gltf_primitive.cpp PROPERTIES COMPILE_OPTIONS "-Wno-conversion;-Wno-shadow;-Wno-pedantic;-Wno-unused-parameter;-Wno-extra")
