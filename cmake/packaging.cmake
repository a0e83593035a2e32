# What `cmake --install` and `cpack -G DEB` ship (docs/ARCHITECTURE.md, "Installing"):
#   runtime      bin/wenn, bin/wenn-view and the viewer (share/wenn/viewer): the Debian
#                package `wenn`
#   python       the Python module and its stub: `python3-wenn`
#   development  the libraries, their public headers and the CMake package wennConfig.cmake
#                (find_package(wenn) gives wenn::engine, wenn::sapf, ...): `wenn-dev`
# The libraries are the static ones every front end links; the command line's own code
# (tools/common, wenn_tools) is not among them.
include(CMakePackageConfigHelpers)
set(wenn_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/wenn)
install(EXPORT wennTargets NAMESPACE wenn:: DESTINATION ${wenn_cmake_dir}
  COMPONENT development)
configure_package_config_file(cmake/wennConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wennConfig.cmake INSTALL_DESTINATION ${wenn_cmake_dir})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wennConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wennConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/wennConfigVersion.cmake
  DESTINATION ${wenn_cmake_dir} COMPONENT development)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME wenn)
set(CPACK_PACKAGE_VENDOR wenn)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(wenn_portability "")
if(WENN_NATIVE)
  # A -march=native build runs only on CPUs with the building machine's vector units; the
  # version says so (0.1.0+native), so such a package is never taken for a portable one.
  # Configure with -DWENN_NATIVE=OFF for a package to hand on.
  set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION}+native)
  set(wenn_portability "\nBuilt with -march=native: it runs only on CPUs with the vector units\nof the machine that built it.")
endif()
set(WENN_PACKAGE_MAINTAINER "wenn project <wenn@invalid>" CACHE STRING
  "The Maintainer field of the Debian packages")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER ${WENN_PACKAGE_MAINTAINER})
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime development)
if(WENN_BUILD_PYTHON)
  list(APPEND CPACK_COMPONENTS_ALL python)
endif()

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME wenn)
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
  "Wave Expansion Neural Network simulator and motion planner\nThe wenn command (simulate, plan, replay, verify, rs) and the run-file\nviewer wenn-view.${wenn_portability}")
# Depends from the ELF files themselves (dpkg-shlibdeps, in dpkg-dev): libtbb12,
# libhdf5-103-1, libspdlog1.10, ... as Debian names the libraries they load.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
# The viewer's (wenn plan --figures); the wenn command runs without them.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "python3-numpy, python3-h5py, python3-matplotlib")

# The module is built for one Python (wenn.cpython-3XY-...so), and hands out numpy arrays.
math(EXPR wenn_next_python_minor "${Python3_VERSION_MINOR} + 1")
set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-wenn)
set(CPACK_COMPONENT_PYTHON_DESCRIPTION
  "Wave Expansion Neural Network simulator: Python module\nimport wenn: simulate on numpy arrays, read run files, plan scenarios.${wenn_portability}")
set(CPACK_DEBIAN_PYTHON_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS
  "python3 (>= 3.${Python3_VERSION_MINOR}), python3 (<< 3.${wenn_next_python_minor}), python3-numpy")

set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_NAME wenn-dev)
set(CPACK_COMPONENT_DEVELOPMENT_DESCRIPTION
  "Wave Expansion Neural Network simulator: libraries and headers\nThe engine, the SAPF neuron model and the planning libraries, static, with\ntheir headers and a CMake package: find_package(wenn) gives wenn::engine,\nwenn::sapf, ...${wenn_portability}")
# What wennConfig.cmake finds for the final link, and the headers the public ones include.
if(WENN_PARALLEL_BACKEND STREQUAL "tbb")
  set(wenn_dev_tbb "libtbb-dev, ")
endif()
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS
  "${wenn_dev_tbb}libhdf5-dev, libspdlog-dev, libeigen3-dev, libboost-dev")
include(CPack)
