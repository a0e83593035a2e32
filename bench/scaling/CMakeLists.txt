# Issue 5: the scaling study (bench/SCALING.md). bench/scaling/run_scaling.sh builds and
# runs it; grid.hpp (the shared benchmark grid and plain BFS) lives one folder up.
add_executable(bench_scaling scaling.cpp)
target_include_directories(bench_scaling PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(bench_scaling PRIVATE wenn_runfile wenn_sapf wenn_warnings)
