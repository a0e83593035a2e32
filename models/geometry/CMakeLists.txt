# Polygons, C-obstacles (type A/B contacts), rasterised C-space. Boost.Geometry for the
# exact predicates.
find_package(Boost REQUIRED)
add_library(wenn_geometry src/geometry.cpp)
target_include_directories(wenn_geometry PUBLIC include)
target_link_libraries(wenn_geometry PUBLIC wenn_warnings PRIVATE Boost::headers)
