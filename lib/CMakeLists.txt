# The core (decode, validate, encode, expand, clips, sample) needs the standard library and
# GLM alone. image.cpp and image_convert.cpp are the files that use stb, png_encode.cpp the one that uses libpng; the gltf*.cpp
# and import_gltf*.cpp stage files the ones that use tinygltf (gltf.cpp alone compiles it);
# render.cpp, render_gl.cpp and render_vat.cpp the ones that use EGL and GL (through libepoxy,
# which loads libEGL only when used).
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

# The sources compile once, position-independent, into md2_objects; the static md2core (which
# the tools, tests, fuzzers and benchmarks link, installed as libmd2.a / md2tool::md2_static)
# and the shared md2_shared (libmd2.so / md2tool::md2) are both made from those objects.
add_library(md2_objects OBJECT
  src/bake.cpp
  src/camera.cpp
  src/clips.cpp
  src/decode.cpp
  src/diagnostics.cpp
  src/draco.cpp
  src/encode.cpp
  src/engine_docs.cpp
  src/engine_facts.cpp
  src/engine_q2pro.cpp
  src/engine_quake2.cpp
  src/engine_yamagi.cpp
  src/engines.cpp
  src/expand.cpp
  src/gltf.cpp
  src/gltf_animation.cpp
  src/gltf_buffer.cpp
  src/gltf_geometry.cpp
  src/gltf_materials.cpp
  src/gltf_primitive.cpp
  src/image.cpp
  src/image_convert.cpp
  src/import_build.cpp
  src/import_gltf.cpp
  src/import_gltf_accessor.cpp
  src/import_gltf_anim.cpp
  src/import_gltf_scene.cpp
  src/import_obj.cpp
  src/normals.cpp
  src/obj.cpp
  src/pak.cpp
  src/pcx.cpp
  src/pcx_palette.cpp
  src/png_encode.cpp
  src/render.cpp
  src/render_gl.cpp
  src/render_vat.cpp
  src/sample.cpp
  src/vat.cpp
)
set_target_properties(md2_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
find_package(PNG REQUIRED)
set(MD2_PRIVATE_DEPS PkgConfig::STB PkgConfig::EPOXY PNG::PNG nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer draco::draco)
target_include_directories(md2_objects PUBLIC include PRIVATE src)
target_link_libraries(md2_objects PUBLIC glm::glm PRIVATE ${MD2_PRIVATE_DEPS})

include(GNUInstallDirs)
add_library(md2core STATIC $<TARGET_OBJECTS:md2_objects>)
add_library(md2_shared SHARED $<TARGET_OBJECTS:md2_objects>)
foreach(target md2core md2_shared)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC glm::glm)
endforeach()
target_link_libraries(md2_shared PRIVATE ${MD2_PRIVATE_DEPS})
# A static consumer links the private dependencies itself (md2core compiles nothing: its
# objects are md2_objects'). In the build tree they are the imported targets; installed, plain
# library names (as md2.pc's Libs.private), so that find_package(md2tool) needs only GLM
# (nlohmann_json is header-only: nothing to link).
foreach(dep ${MD2_PRIVATE_DEPS})
  target_link_libraries(md2core INTERFACE $<BUILD_INTERFACE:$<LINK_ONLY:${dep}>>)
endforeach()
set(MD2_STATIC_LINK_LIBS stb epoxy png meshoptimizer draco)
foreach(lib ${MD2_STATIC_LINK_LIBS})
  target_link_libraries(md2core INTERFACE $<INSTALL_INTERFACE:${lib}>)
endforeach()
set(MD2_STATIC_LINK_LIBS ${MD2_STATIC_LINK_LIBS} PARENT_SCOPE)
set_target_properties(md2core PROPERTIES OUTPUT_NAME md2 EXPORT_NAME md2_static)
# While the major version is 0 every minor release may break the ABI: the soname carries it.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(MD2_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(MD2_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
set(MD2_SOVERSION ${MD2_SOVERSION} PARENT_SCOPE)
set_target_properties(md2_shared PROPERTIES OUTPUT_NAME md2 EXPORT_NAME md2
  VERSION ${PROJECT_VERSION} SOVERSION ${MD2_SOVERSION})
# tinygltf is compiled into gltf.cpp (writer only, image code off; the other gltf_*.cpp files
# include its header through gltf_internal.hpp) rather than linked from
# libtinygltf.so, so no other library's copy of its symbols (libdraco exports one) can be
# picked up at link time.
# Draco's headers do not build cleanly under the project's warnings.
set_source_files_properties(src/draco.cpp PROPERTIES COMPILE_OPTIONS "-Wno-conversion;-Wno-shadow;-Wno-pedantic;-Wno-unused-parameter;-Wno-extra;-Wno-sign-conversion;-Wno-old-style-cast;-Wno-useless-cast")
set_source_files_properties(src/import_gltf.cpp src/import_gltf_accessor.cpp src/import_gltf_anim.cpp src/import_gltf_scene.cpp src/gltf.cpp src/gltf_animation.cpp src/gltf_buffer.cpp src/gltf_geometry.cpp
  src/gltf_materials.cpp src/gltf_primitive.cpp PROPERTIES COMPILE_OPTIONS "-Wno-conversion;-Wno-shadow;-Wno-pedantic;-Wno-unused-parameter;-Wno-extra")

# Installed as libmd2 (shared: runtime component "lib", namelink with the headers) and its one
# header; the CMake package and md2.pc are written at the top level (cmake/install.cmake).
install(TARGETS md2_shared md2core EXPORT md2toolTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT lib NAMELINK_COMPONENT dev
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
# `cmake --install --strip` and CPack strip executables and shared libraries; the archive's
# debug information (40 MB of it) goes too, as Debian's dh_strip does.
install(CODE "
  if(CMAKE_INSTALL_DO_STRIP)
    execute_process(COMMAND \"${CMAKE_STRIP}\" --strip-debug
      \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/$<TARGET_FILE_NAME:md2core>\" COMMAND_ERROR_IS_FATAL ANY)
  endif()
" COMPONENT dev)
install(FILES include/md2/md2.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/md2 COMPONENT dev)
