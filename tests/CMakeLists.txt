find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(md2_tests
  test_decode.cpp
  test_diagnostics.cpp
  test_encode.cpp
  test_clips.cpp
  test_cli.cpp
  test_corpus.cpp
  test_gltf.cpp
  test_convert.cpp
)
target_link_libraries(md2_tests PRIVATE md2core md2cli GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(md2_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(md2_tests PRIVATE
  MD2_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MD2_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/corpus")
gtest_discover_tests(md2_tests DISCOVERY_TIMEOUT 60)
