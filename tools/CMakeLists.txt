# The command line: everything that touches files, flags, stdout/stderr and exit codes.
add_library(md2cli STATIC
  md2tool/cli.cpp
  md2tool/batch.cpp
  md2tool/inputs.cpp
  md2tool/io.cpp
  md2tool/cmd_info.cpp
  md2tool/cmd_sample.cpp
  md2tool/cmd_convert.cpp
  md2tool/skins.cpp
  md2tool/gamefs.cpp
  md2tool/player.cpp
  md2tool/parts.cpp
  md2tool/resolve.cpp
  md2tool/cmd_bake.cpp
  md2tool/cmd_render.cpp
  md2tool/obj_out.cpp

)
target_include_directories(md2cli PUBLIC md2tool)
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
