# Polygons, C-obstacles (type A/B contacts), rasterised C-space. Eigen for points and
# rigid motions (public: they are the API's types), Boost.Geometry for the exact
# predicates.
find_package(Boost REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(wenn_geometry src/geometry.cpp src/convex_pieces.cpp src/cspace.cpp src/orientation.cpp)
wenn_install_library(wenn_geometry geometry)
target_link_libraries(wenn_geometry PUBLIC $<BUILD_INTERFACE:wenn_warnings> Eigen3::Eigen PRIVATE Boost::headers)
