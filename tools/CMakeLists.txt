add_subdirectory(common)

# The `wenn` command line. Built at build/wenn so the README's commands stay short.
add_executable(wenn wenn/main.cpp wenn/simulate.cpp wenn/progress.cpp
  wenn/replay.cpp wenn/verify.cpp
  wenn/plan.cpp wenn/coordinate.cpp wenn/rs.cpp)
target_compile_definitions(wenn PRIVATE WENN_VERSION="${PROJECT_VERSION}"
  WENN_VIEWER="${PROJECT_SOURCE_DIR}/tools/viewer/wenn_view.py")
target_link_libraries(wenn PRIVATE wenn_tools wenn_engine wenn_sapf wenn_maps wenn_planning wenn_coordination wenn_kinematics wenn_warnings CLI11::CLI11 spdlog::spdlog)
set_target_properties(wenn PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
