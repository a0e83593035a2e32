# Path coordination of several robots (sections 4.5, 4.6.3): paths resampled, the
# coordination diagram, and the schedule from a WENN field over it.
add_library(wenn_coordination src/path.cpp src/coordination.cpp)
target_include_directories(wenn_coordination PUBLIC include)
target_link_libraries(wenn_coordination PUBLIC wenn_engine wenn_geometry wenn_kinematics wenn_warnings)
