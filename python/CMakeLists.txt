# The Python module `wenn` (docs/PYTHON.md), built at build/python/wenn*.so beside its
# type stub, so that PYTHONPATH=build/python finds both; `cmake --install` puts them
# where Debian's Python looks (/usr/local/lib/python3.X/dist-packages by default).
set(PYBIND11_FINDPYTHON ON) # the Python3 found above, not pybind11's own search
find_package(pybind11 2.10 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation (serial and slow here, and the engine is in the
# static libraries anyway); symbols stay hidden as pybind11 wants.
pybind11_add_module(wenn_python MODULE NO_EXTRAS src/module.cpp src/common.cpp src/state.cpp
  src/run_file.cpp src/plan.cpp)
set_target_properties(wenn_python PROPERTIES OUTPUT_NAME wenn
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(wenn_python PRIVATE WENN_VERSION="${PROJECT_VERSION}")
target_link_libraries(wenn_python PRIVATE wenn_tools wenn_scenario wenn_warnings)
configure_file(wenn.pyi ${CMAKE_BINARY_DIR}/python/wenn.pyi COPYONLY)

set(WENN_PYTHON_INSTALL_DIR "lib/python3.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
  "Where `cmake --install` puts the Python module, relative to the prefix")
install(TARGETS wenn_python LIBRARY DESTINATION ${WENN_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES wenn.pyi DESTINATION ${WENN_PYTHON_INSTALL_DIR} COMPONENT python)
