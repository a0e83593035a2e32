# Scenario files: the thesis's workspace format plus Start/Goal/Settings.
add_library(wenn_scenario src/scenario.cpp src/text.cpp src/shapes.cpp src/load.cpp)
wenn_install_library(wenn_scenario scenario)
target_link_libraries(wenn_scenario PUBLIC wenn_engine wenn_planning $<BUILD_INTERFACE:wenn_warnings>)
