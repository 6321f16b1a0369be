cmake_minimum_required(VERSION 3.25)
# Release by default, at -O2 (RelWithDebInfo's optimisation) without debug information, which
# costs a third of the compile time and nothing md2tool uses; the sanitizer build (Makefile)
# keeps line tables for its reports.
set(CMAKE_CXX_FLAGS_RELEASE_INIT "-O2 -DNDEBUG")
project(md2tool VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
# ccache where it is present: a second build of the same sources (make test's after a change,
# another clone) compiles only what changed.
find_program(MD2_CCACHE ccache)
if(MD2_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MD2_CCACHE})
endif()

option(MD2_WERROR "Treat warnings as errors" OFF)
option(MD2_BUILD_TESTS "Build the tests" ON)
option(MD2_FUZZ "Build the libFuzzer targets (clang)" OFF)
set(MD2_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
# The command line's and the tests' files compiled eight to a translation unit: each of them
# parses CLI11, JSON and GoogleTest and instantiates the same templates, so a full build (make
# test builds twice on a fresh clone) takes minutes less. Names in their anonymous namespaces
# must therefore differ across files. -DMD2_UNITY_BUILD=OFF compiles them one by one (an edit
# then recompiles one file, not its batch).
option(MD2_UNITY_BUILD "Compile tools/ and tests/ sources in batches of eight" ON)
function(md2_unity target)
  if(MD2_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(MD2_WERROR)
  add_compile_options(-Werror)
endif()
if(MD2_SANITIZE)
  add_compile_options(-fsanitize=${MD2_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${MD2_SANITIZE})
endif()
if(MD2_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link -fsanitize-coverage-ignorelist=${PROJECT_SOURCE_DIR}/fuzz/coverage-ignore.txt)
endif()

find_package(glm REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(draco REQUIRED)

add_subdirectory(lib)
add_subdirectory(tools)
add_subdirectory(bench)
if(MD2_FUZZ)
  add_subdirectory(fuzz)
endif()

# make install / make deb: the CMake package, md2.pc, man pages, completions, docs, CPack.
include(cmake/install.cmake)

if(MD2_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
