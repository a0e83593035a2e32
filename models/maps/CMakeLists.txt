# Occupancy grids read from image maps (PGM) and Moving AI .map files.
add_library(wenn_maps src/map_io.cpp)
target_include_directories(wenn_maps PUBLIC include)
target_link_libraries(wenn_maps PUBLIC wenn_engine wenn_warnings)
