# Occupancy grids read from image maps (PGM) and Moving AI .map files.
add_library(wenn_maps src/map_io.cpp)
wenn_install_library(wenn_maps maps)
target_link_libraries(wenn_maps PUBLIC wenn_engine $<BUILD_INTERFACE:wenn_warnings>)
