# Benchmarks: programs that print figures. Never run by `make test`.
# Micro-benchmarks of each stage need Google Benchmark (Debian's libbenchmark-dev).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(md2-bench-stages stages.cpp)
  target_link_libraries(md2-bench-stages PRIVATE md2core benchmark::benchmark)
endif()
