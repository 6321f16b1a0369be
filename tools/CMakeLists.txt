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
