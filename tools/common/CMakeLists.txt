# What the command line and the Python module both do: simulate a field over an
# occupancy grid, verify a run file, pick a field and cycle to replay, plan a robot,
# set up logging.
# Each caller only parses its arguments and prints or returns the result.
add_library(wenn_tools src/simulate.cpp src/verify.cpp src/replay.cpp src/plan.cpp
  src/coordinate.cpp src/plan_scenario.cpp src/status.cpp src/logging.cpp src/outputs.cpp
  src/paths.cpp)
target_include_directories(wenn_tools PUBLIC include)
target_link_libraries(wenn_tools PUBLIC wenn_engine wenn_runfile wenn_sapf wenn_planning wenn_coordination wenn_warnings
  spdlog::spdlog)
# The MPI build: `wenn simulate` and `wenn plan` over MPI ranks.
if(WENN_MPI)
  target_sources(wenn_tools PRIVATE src/simulate_mpi.cpp src/plan_mpi.cpp)
endif()
