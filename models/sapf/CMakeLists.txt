# The SAPF neuron of the thesis (eq. 3.9-3.12): header only, pure functions.
add_library(wenn_sapf INTERFACE)
wenn_install_library(wenn_sapf sapf)
target_link_libraries(wenn_sapf INTERFACE wenn_engine)
