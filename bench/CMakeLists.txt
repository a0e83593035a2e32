find_package(benchmark REQUIRED)
add_executable(bench_field bench_field.cpp)
target_link_libraries(bench_field PRIVATE wenn_engine wenn_sapf wenn_warnings benchmark::benchmark)

# Peak RSS per neuron of one stepper, one fresh process per measurement.
add_executable(bench_memory bench_memory.cpp)
target_link_libraries(bench_memory PRIVATE wenn_engine wenn_sapf wenn_warnings)
add_subdirectory(scaling)

# Shortest Reeds-Shepp query, ours against OMPL's (the only other target linking OMPL
# is test_reeds_shepp; libompl.so alone, as there).
find_package(ompl REQUIRED)
find_library(WENN_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} REQUIRED)
add_executable(bench_reeds_shepp bench_reeds_shepp.cpp)
target_include_directories(bench_reeds_shepp SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(bench_reeds_shepp PRIVATE wenn_kinematics wenn_warnings benchmark::benchmark ${WENN_OMPL_LIBRARY})
