find_package(benchmark REQUIRED)
add_executable(bench_field bench_field.cpp)
target_link_libraries(bench_field PRIVATE wenn_engine wenn_sapf wenn_warnings benchmark::benchmark)

# Peak RSS per neuron of one stepper, one fresh process per measurement.
add_executable(bench_memory bench_memory.cpp)
target_link_libraries(bench_memory PRIVATE wenn_engine wenn_sapf wenn_warnings)
add_subdirectory(scaling)

# C-space build: the centre test against the sound box test (bench/README.md).
add_executable(bench_cspace bench_cspace.cpp)
target_link_libraries(bench_cspace PRIVATE wenn_planning wenn_warnings benchmark::benchmark)
target_compile_definitions(bench_cspace PRIVATE WENN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
