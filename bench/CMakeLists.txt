# Benchmarks: programs that print figures. Never run by `make test`.
add_executable(md2-bench-stages stages.cpp)
target_link_libraries(md2-bench-stages PRIVATE md2core)
