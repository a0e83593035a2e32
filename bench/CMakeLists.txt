find_package(benchmark REQUIRED)
add_executable(bench_field bench_field.cpp)
target_link_libraries(bench_field PRIVATE wenn_engine wenn_sapf wenn_warnings benchmark::benchmark)

# Peak RSS per neuron of one stepper, one fresh process per measurement.
add_executable(bench_memory bench_memory.cpp)
target_link_libraries(bench_memory PRIVATE wenn_engine wenn_sapf wenn_warnings)
add_subdirectory(scaling)
add_subdirectory(whole_process)

# C-space build: the centre test against the sound box test (bench/README.md).
add_executable(bench_cspace bench_cspace.cpp)
target_link_libraries(bench_cspace PRIVATE wenn_scenario wenn_warnings benchmark::benchmark)
target_compile_definitions(bench_cspace PRIVATE WENN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Shortest Reeds-Shepp query, ours against OMPL's (libompl.so alone, as for
# test_reeds_shepp; no library links OMPL).
add_executable(bench_reeds_shepp bench_reeds_shepp.cpp)
target_link_libraries(bench_reeds_shepp PRIVATE wenn_kinematics wenn_warnings benchmark::benchmark)
if(WENN_WITH_OMPL)
  target_include_directories(bench_reeds_shepp SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(bench_reeds_shepp PRIVATE ${WENN_OMPL_LIBRARY})
  target_compile_definitions(bench_reeds_shepp PRIVATE WENN_HAVE_OMPL)
endif()

# The car-like converter on case 4 (bench/README.md).
add_executable(bench_carlike bench_carlike.cpp)
target_link_libraries(bench_carlike PRIVATE wenn_scenario wenn_warnings benchmark::benchmark)
target_compile_definitions(bench_carlike PRIVATE WENN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The coordination space against the number of robots (bench/README.md).
add_executable(bench_coordination bench_coordination.cpp)
target_link_libraries(bench_coordination PRIVATE wenn_coordination wenn_sapf wenn_warnings benchmark::benchmark)

# The event stepper at rank 3 and 4 against a k-D BFS floor, and the sweep's update
# rate at rank 2 and 3 (bench/README.md, "The engine at high rank").
add_executable(bench_high_rank high_rank.cpp)
target_link_libraries(bench_high_rank PRIVATE wenn_runfile wenn_sapf wenn_warnings)

# Peak memory per neuron of a whole simulation as the tools run it, by rank, stepper
# and output (bench/README.md, "Bytes per neuron").
add_executable(bench_bytes_per_neuron bytes_per_neuron.cpp)
target_link_libraries(bench_bytes_per_neuron PRIVATE wenn_tools wenn_warnings)

# All of them: cmake --build build --target benchmarks
add_custom_target(benchmarks)
add_dependencies(benchmarks bench_field bench_memory bench_cspace bench_reeds_shepp bench_carlike
  bench_coordination bench_scaling wenn_floor bench_high_rank bench_bytes_per_neuron)

# OMPL's sampling planners on car-like scenarios, the reference of wenn's car-like
# converter (carlike_vs_ompl/README.md); libompl.so alone, as above.
if(WENN_WITH_OMPL)
  add_executable(bench_carlike_ompl carlike_vs_ompl/ompl_carlike.cpp)
  target_link_libraries(bench_carlike_ompl PRIVATE wenn_scenario wenn_planning wenn_geometry wenn_warnings
    ${WENN_OMPL_LIBRARY})
  target_include_directories(bench_carlike_ompl SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  add_dependencies(benchmarks bench_carlike_ompl)
endif()
