# The SAPF neuron of the thesis (eq. 3.9-3.12): header only, pure functions.
add_library(wenn_sapf INTERFACE)
target_include_directories(wenn_sapf INTERFACE include)
target_link_libraries(wenn_sapf INTERFACE wenn_engine)
