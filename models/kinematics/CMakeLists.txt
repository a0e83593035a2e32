# Car-like kinematics: Reeds-Shepp curves (sections 4.4.2, 4.6.2, 5.2). Eigen for poses;
# the engine only for its error types.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(wenn_kinematics src/reeds_shepp.cpp)
wenn_install_library(wenn_kinematics kinematics)
target_link_libraries(wenn_kinematics PUBLIC Eigen3::Eigen $<BUILD_INTERFACE:wenn_warnings> PRIVATE wenn_engine)
