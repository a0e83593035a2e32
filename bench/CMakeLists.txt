find_package(benchmark REQUIRED)
add_executable(bench_field bench_field.cpp)
target_link_libraries(bench_field PRIVATE wenn_engine wenn_sapf wenn_warnings benchmark::benchmark)
