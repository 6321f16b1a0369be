# The library in four parts, each of object libraries that see only their own dependencies
# (docs/architecture.md): core (std + GLM), image (+ stb, libpng, libdeflate, giflib), glTF in three
# (common, writer, reader: + tinygltf, nlohmann/json, meshoptimizer, Draco), render (+ EGL through
# libepoxy, which loads libEGL only when used). tinygltf is compiled into gltf/common/tinygltf.cpp
# alone.
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_package(PNG REQUIRED)
find_package(GIF REQUIRED)

# Each part's folders (docs/architecture.md's layout table). Quoted includes name a header of
# another folder from src/ ("core/common/reader.hpp"); a header in the same folder by its name.
file(GLOB MD2_CORE_SOURCES CONFIGURE_DEPENDS src/core/*/*.cpp)  # for the include check
file(GLOB MD2_CORE_HEADERS CONFIGURE_DEPENDS src/core/*/*.hpp)
file(GLOB MD2_IMAGE_SOURCES CONFIGURE_DEPENDS src/image/*.cpp)
file(GLOB MD2_GLTF_COMMON_SOURCES CONFIGURE_DEPENDS src/gltf/common/*.cpp)
file(GLOB MD2_GLTF_WRITER_SOURCES CONFIGURE_DEPENDS src/gltf/writer/*.cpp)
file(GLOB MD2_GLTF_READER_SOURCES CONFIGURE_DEPENDS src/gltf/reader/*.cpp)
set(MD2_GLTF_SOURCES ${MD2_GLTF_COMMON_SOURCES} ${MD2_GLTF_WRITER_SOURCES} ${MD2_GLTF_READER_SOURCES})
file(GLOB MD2_RENDER_SOURCES CONFIGURE_DEPENDS src/render/*.cpp)

# The core may include the standard library, GLM, its own headers, md2/core.hpp and md2/content.hpp, nothing
# else: checked here, so a core file that reaches for another library fails the build.
include(${PROJECT_SOURCE_DIR}/cmake/check_core_includes.cmake)
md2_check_core_includes(${CMAKE_CURRENT_SOURCE_DIR}/include/md2/core.hpp ${CMAKE_CURRENT_SOURCE_DIR}/include/md2/content.hpp
  ${MD2_CORE_SOURCES} ${MD2_CORE_HEADERS})

# The core's folders, bottom to top as the layout table orders them, each its own object library.
# For each folder a shared library of it and the folders below it links with --no-undefined
# (md2_core_layer_<folder>, built with the rest), so a call from a folder into one above it, which
# no include check can see (the core's functions are all declared in md2/core.hpp), fails the
# build.
set(MD2_CORE_FOLDERS common engines format content frames interchange)
foreach(source ${MD2_CORE_SOURCES})
  get_filename_component(dir ${source} DIRECTORY)
  get_filename_component(folder ${dir} NAME)
  if(NOT folder IN_LIST MD2_CORE_FOLDERS)
    message(FATAL_ERROR "${source}: lib/src/core/${folder}/ is not in MD2_CORE_FOLDERS (lib/CMakeLists.txt)")
  endif()
endforeach()
set(MD2_CORE_OBJECTS)
foreach(folder ${MD2_CORE_FOLDERS})
  file(GLOB sources CONFIGURE_DEPENDS src/core/${folder}/*.cpp)
  add_library(md2_core_${folder}_objects OBJECT ${sources})
  target_include_directories(md2_core_${folder}_objects PUBLIC include PRIVATE src)
  target_link_libraries(md2_core_${folder}_objects PUBLIC glm::glm)
  set_target_properties(md2_core_${folder}_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
  list(APPEND MD2_CORE_OBJECTS $<TARGET_OBJECTS:md2_core_${folder}_objects>)
  add_library(md2_core_layer_${folder} SHARED ${MD2_CORE_OBJECTS})
  target_link_options(md2_core_layer_${folder} PRIVATE -Wl,--no-undefined)
endforeach()

add_library(md2_image_objects OBJECT ${MD2_IMAGE_SOURCES})
target_include_directories(md2_image_objects PUBLIC include PRIVATE src)
target_link_libraries(md2_image_objects PUBLIC glm::glm PRIVATE PkgConfig::STB PNG::PNG PkgConfig::DEFLATE GIF::GIF)

# The glTF part in three folders, each its own object library: common (tinygltf's one
# configuration and implementation, the GLB container, Draco, the helper threads), the writer,
# and the reader with the fitting. The writer and the reader never include or call each other.
add_library(md2_gltf_common_objects OBJECT ${MD2_GLTF_COMMON_SOURCES})
target_link_libraries(md2_gltf_common_objects PRIVATE nlohmann_json::nlohmann_json draco::draco)
add_library(md2_gltf_writer_objects OBJECT ${MD2_GLTF_WRITER_SOURCES})
target_link_libraries(md2_gltf_writer_objects PRIVATE nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)
add_library(md2_gltf_reader_objects OBJECT ${MD2_GLTF_READER_SOURCES})
target_link_libraries(md2_gltf_reader_objects PRIVATE nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)
foreach(part md2_gltf_common_objects md2_gltf_writer_objects md2_gltf_reader_objects)
  target_include_directories(${part} PUBLIC include PRIVATE src)
  target_link_libraries(${part} PUBLIC glm::glm)
endforeach()
# Draco's and tinygltf's headers do not build cleanly under the project's warnings.
set_source_files_properties(src/gltf/common/draco.cpp PROPERTIES COMPILE_OPTIONS "-Wno-conversion;-Wno-shadow;-Wno-pedantic;-Wno-unused-parameter;-Wno-extra;-Wno-sign-conversion;-Wno-old-style-cast;-Wno-useless-cast")
foreach(f ${MD2_GLTF_SOURCES})
  if(NOT f MATCHES "draco.cpp$")
    set_source_files_properties(${f} PROPERTIES COMPILE_OPTIONS "-Wno-conversion;-Wno-shadow;-Wno-pedantic;-Wno-unused-parameter;-Wno-extra")
  endif()
endforeach()

add_library(md2_render_objects OBJECT ${MD2_RENDER_SOURCES})
target_include_directories(md2_render_objects PUBLIC include PRIVATE src)
target_link_libraries(md2_render_objects PUBLIC glm::glm PRIVATE PkgConfig::EPOXY)

set(MD2_PARTS md2_image_objects md2_gltf_common_objects md2_gltf_writer_objects
  md2_gltf_reader_objects md2_render_objects)
set(MD2_OBJECTS ${MD2_CORE_OBJECTS})
foreach(part ${MD2_PARTS})
  set_target_properties(${part} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  list(APPEND MD2_OBJECTS $<TARGET_OBJECTS:${part}>)
endforeach()
set(MD2_PRIVATE_DEPS PkgConfig::STB PkgConfig::EPOXY PNG::PNG PkgConfig::DEFLATE GIF::GIF nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer draco::draco)

include(GNUInstallDirs)
# The static md2core (which the tools, tests, fuzzers and benchmarks link, installed as
# libmd2.a / md2tool::md2_static) and the shared md2_shared (libmd2.so / md2tool::md2) hold
# all four parts; md2_core_static and md2_core_shared (libmd2-core.a / .so,
# md2tool::md2_core_static / md2tool::md2_core) the core alone, linking GLM alone.
add_library(md2core STATIC ${MD2_OBJECTS})
add_library(md2_shared SHARED ${MD2_OBJECTS})
add_library(md2_core_static STATIC ${MD2_CORE_OBJECTS})
add_library(md2_core_shared SHARED ${MD2_CORE_OBJECTS})
foreach(target md2core md2_shared md2_core_static md2_core_shared)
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
set(MD2_STATIC_LINK_LIBS stb epoxy png deflate gif meshoptimizer draco)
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
set_target_properties(md2_core_static PROPERTIES OUTPUT_NAME md2-core EXPORT_NAME md2_core_static)
set_target_properties(md2_core_shared PROPERTIES OUTPUT_NAME md2-core EXPORT_NAME md2_core
  VERSION ${PROJECT_VERSION} SOVERSION ${MD2_SOVERSION})
# A shared library with an undefined symbol fails to link: so libmd2-core.so cannot quietly
# call into another part.
target_link_options(md2_core_shared PRIVATE -Wl,--no-undefined)

# Installed as libmd2 and libmd2-core (shared: runtime component "lib", namelink with the
# headers) and their headers; the CMake package and md2.pc are written at the top level (cmake/install.cmake).
install(TARGETS md2_shared md2core md2_core_shared md2_core_static EXPORT md2toolTargets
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
install(FILES include/md2/md2.hpp include/md2/core.hpp include/md2/content.hpp include/md2/gltf.hpp include/md2/image.hpp include/md2/render.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/md2 COMPONENT dev)
