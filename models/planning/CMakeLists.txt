# Planning on the simulated field: C-space to WENN, steepest descent, paths; car-like
# paths from Reeds-Shepp curves (section 4.6.2).
add_library(wenn_planning src/holonomic.cpp src/carlike.cpp src/carlike_search.cpp
            src/certifiers.cpp)
wenn_install_library(wenn_planning planning)
target_link_libraries(wenn_planning PUBLIC wenn_engine wenn_sapf wenn_geometry wenn_kinematics $<BUILD_INTERFACE:wenn_warnings>)
