# The command line: everything that touches files, flags, stdout/stderr and exit codes.
add_library(md2cli STATIC
  md2tool/cli.cpp
  md2tool/cli_codes.cpp
  md2tool/batch.cpp
  md2tool/inputs.cpp
  md2tool/io.cpp
  md2tool/malloc_policy.cpp
  md2tool/cmd_info.cpp
  md2tool/verdicts.cpp
  md2tool/cmd_sample.cpp
  md2tool/cmd_convert.cpp
  md2tool/cmd_import.cpp
  md2tool/import_fit.cpp
  md2tool/import_in.cpp
  md2tool/skins.cpp
  md2tool/gamefs.cpp
  md2tool/player.cpp
  md2tool/parts.cpp
  md2tool/resolve.cpp
  md2tool/cmd_bake.cpp
  md2tool/bake_out.cpp
  md2tool/vat_out.cpp
  md2tool/cmd_render.cpp
  md2tool/render_scene.cpp
  md2tool/render_output.cpp
  md2tool/render_anim.cpp
  md2tool/obj_out.cpp
  md2tool/cmd_catalog.cpp
  md2tool/catalog_assets.cpp
  md2tool/catalog_html.cpp
  md2tool/catalog_index.cpp
  md2tool/catalog_manifest.cpp
  md2tool/catalog_model.cpp
  md2tool/catalog_page.cpp
  md2tool/catalog_render.cpp
  md2tool/catalog_viewer.cpp

)
target_include_directories(md2cli PUBLIC md2tool)
md2_unity(md2cli)
# In the sanitizer build the command line's own code is compiled without optimisation: CLI11's
# header-only templates make its files the slowest to build, and the suite runs them briefly.
if(MD2_SANITIZE)
  target_compile_options(md2cli PRIVATE -O0)
endif()
find_package(Threads REQUIRED)
target_link_libraries(md2cli PUBLIC md2core Threads::Threads PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(md2cli PRIVATE MD2TOOL_VERSION="${PROJECT_VERSION}")

add_executable(md2tool md2tool/main.cpp)
target_link_libraries(md2tool PRIVATE md2cli)

# Writes docs/diagnostics.md from the library's code table (`make docs`).
add_executable(md2-gen-docs gen_docs.cpp)
target_link_libraries(md2-gen-docs PRIVATE md2core)

# md2tool links the static core, so the installed binary needs no libmd2.so.
include(GNUInstallDirs)
install(TARGETS md2tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tool)

# Man pages and shell completions generated from the App that run() parses (clidocs.hpp);
# `make docs` writes them and tests/test_cli_docs.cpp fails when the committed ones are stale.
target_sources(md2cli PRIVATE md2tool/cli_model.cpp md2tool/manpages.cpp md2tool/completions.cpp)
add_executable(md2-gen-cli-docs gen_cli_docs.cpp)
target_link_libraries(md2-gen-cli-docs PRIVATE md2cli)
# The docs' pictures (docs/images/images.txt), drawn by md2tool itself; tests/test_doc_images.cpp
# fails when the committed ones are stale.
target_sources(md2cli PRIVATE md2tool/doc_images.cpp)
add_executable(md2-gen-doc-images gen_doc_images.cpp)
target_link_libraries(md2-gen-doc-images PRIVATE md2cli)
add_dependencies(md2-gen-doc-images md2tool-oiio)

# md2tool-oiio.so: OpenImageIO behind a C table (imageio/md2_imageio.h), opened with dlopen on
# first need (md2tool/imageio.cpp) so that its ~0.45 s start-up stays off the PCX/PNG/TGA/JPEG/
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
target_sources(md2cli PRIVATE md2tool/imageio.cpp)
target_include_directories(md2cli PRIVATE imageio)
target_link_libraries(md2cli PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(md2cli PRIVATE MD2TOOL_MODULE_REL="${MD2TOOL_MODULE_REL}")
add_dependencies(md2tool md2tool-oiio)
# Its own Debian package (md2tool-imageio, recommended by md2tool): OpenImageIO and its 260
# libraries are needed only by those who use the formats stb does not cover.
install(TARGETS md2tool-oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/md2tool COMPONENT imageio)
