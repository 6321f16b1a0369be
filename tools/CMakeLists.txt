# The command line: everything that touches files, flags, stdout/stderr and exit codes, in
# folders by stage (docs/architecture.md's layout table), each its own static library that links
# only the folders below it. The linker reads them once, top to bottom (cli, commands, catalog,
# preview, import, outputs, resolve, inputs, base), so a call from one into a library before it
# in that order does not link; siblings (preview and import) are kept apart by the include check
# alone. Quoted includes name a header of
# another folder from tools/md2tool ("base/io.hpp"), one of the same folder by its name.
# md2cli is the whole command line (run()), for md2tool's main(), the tests and the generators.
find_package(Threads REQUIRED)
set(MD2TOOL_STAGES base inputs resolve outputs preview import catalog commands cli)
foreach(stage ${MD2TOOL_STAGES})
  file(GLOB sources CONFIGURE_DEPENDS md2tool/${stage}/*.cpp)
  add_library(md2tool_${stage} STATIC ${sources})
  md2_unity(md2tool_${stage})
  # In the sanitizer build the command line's own code is compiled without optimisation: CLI11's
  # header-only templates make its files the slowest to build, and the suite runs them briefly.
  if(MD2_SANITIZE)
    target_compile_options(md2tool_${stage} PRIVATE -O0)
  endif()
  target_compile_definitions(md2tool_${stage} PRIVATE MD2TOOL_VERSION="${PROJECT_VERSION}")
endforeach()
# options/: plain structs with their defaults, headers only.
add_library(md2tool_options INTERFACE)
target_include_directories(md2tool_base PUBLIC md2tool)
# nlohmann/json is public: base/verdicts.hpp includes it.
target_link_libraries(md2tool_base PUBLIC md2core md2tool_options nlohmann_json::nlohmann_json PRIVATE ${CMAKE_DL_LIBS})
target_link_libraries(md2tool_inputs PUBLIC md2tool_base Threads::Threads PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(md2tool_resolve PUBLIC md2tool_inputs PRIVATE CLI11::CLI11)
target_link_libraries(md2tool_outputs PUBLIC md2tool_resolve)
target_link_libraries(md2tool_preview PUBLIC md2tool_outputs)
target_link_libraries(md2tool_import PUBLIC md2tool_outputs PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(md2tool_catalog PUBLIC md2tool_preview PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(md2tool_commands PUBLIC md2tool_catalog md2tool_import PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(md2tool_cli PUBLIC md2tool_commands PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
add_library(md2cli INTERFACE)
target_link_libraries(md2cli INTERFACE md2tool_cli)

add_executable(md2tool md2tool/main.cpp)
target_link_libraries(md2tool PRIVATE md2cli)

# Writes docs/diagnostics.md from the library's code table (`make docs`).
add_executable(md2-gen-docs gen_docs.cpp)
target_link_libraries(md2-gen-docs PRIVATE md2core)

# md2tool links the static core, so the installed binary needs no libmd2.so.
include(GNUInstallDirs)
install(TARGETS md2tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tool)

# Man pages and shell completions generated from the App that run() parses (cli/clidocs.hpp);
# `make docs` writes them and tests/cli/test_cli_docs.cpp fails when the committed ones are stale.
add_executable(md2-gen-cli-docs gen_cli_docs.cpp)
target_link_libraries(md2-gen-cli-docs PRIVATE md2cli)
# The docs' pictures (docs/images/images.txt), drawn by md2tool itself (cli/doc_images.cpp);
# tests/render/test_doc_images.cpp fails when the committed ones are stale.
add_executable(md2-gen-doc-images gen_doc_images.cpp)
target_link_libraries(md2-gen-doc-images PRIVATE md2cli)
add_dependencies(md2-gen-doc-images md2tool-oiio)

# md2tool-oiio.so: OpenImageIO behind a C table (imageio/md2_imageio.h), opened with dlopen on
# first need (md2tool/base/imageio.cpp) so that its ~0.45 s start-up stays off the PCX/PNG/TGA/JPEG/
# BMP and PNG-preview paths. In the build tree it sits beside md2tool; installed, in
# <libdir>/md2tool/ (MD2TOOL_MODULE_DIR, relative to bin/).
# pkg-config: Debian's OpenImageIO CMake package also requires the openimageio-tools binaries.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET GLOBAL OpenImageIO)
add_library(md2gif STATIC imageio/gif_timing.cpp)
target_include_directories(md2gif PUBLIC imageio)
set_target_properties(md2gif PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(md2tool-oiio MODULE imageio/module.cpp imageio/oiio_decode.cpp imageio/oiio_encode.cpp imageio/exr_header.cpp)
target_link_libraries(md2tool-oiio PRIVATE md2gif PkgConfig::OIIO)
set_target_properties(md2tool-oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# OpenImageIO's headers trip the project's strict warnings.
target_compile_options(md2tool-oiio PRIVATE -Wno-conversion -Wno-shadow -Wno-pedantic -Wno-deprecated-declarations)
file(RELATIVE_PATH MD2TOOL_MODULE_REL ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/md2tool)
target_include_directories(md2tool_base PUBLIC imageio)
target_compile_definitions(md2tool_base PRIVATE MD2TOOL_MODULE_REL="${MD2TOOL_MODULE_REL}")
add_dependencies(md2tool md2tool-oiio)
# Its own Debian package (md2tool-imageio, recommended by md2tool): OpenImageIO and its 260
# libraries are needed only by those who use the formats stb does not cover.
install(TARGETS md2tool-oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/md2tool COMPONENT imageio)
