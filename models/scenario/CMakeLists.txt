# Scenario files: the thesis's workspace format plus Start/Goal/Settings.
add_library(wenn_scenario src/scenario.cpp)
wenn_install_library(wenn_scenario scenario)
target_link_libraries(wenn_scenario PUBLIC wenn_engine $<BUILD_INTERFACE:wenn_warnings>)
