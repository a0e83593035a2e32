# Path coordination of several robots (sections 4.5, 4.6.3): paths resampled, the
# coordination diagram, and the schedule from a WENN field over it.
add_library(wenn_coordination src/path.cpp src/diagram.cpp src/schedule.cpp)
wenn_install_library(wenn_coordination coordination)
target_link_libraries(wenn_coordination PUBLIC wenn_engine wenn_geometry wenn_kinematics $<BUILD_INTERFACE:wenn_warnings>)
