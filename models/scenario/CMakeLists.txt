# Scenario files: the thesis's workspace format plus Start/Goal/Settings.
add_library(wenn_scenario src/scenario.cpp)
target_include_directories(wenn_scenario PUBLIC include)
target_link_libraries(wenn_scenario PUBLIC wenn_engine wenn_warnings)
