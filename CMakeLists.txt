cmake_minimum_required(VERSION 3.20)
# C is enabled because FindHDF5 probes with a .c file.
project(wenn VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(WENN_BUILD_TESTS "Build the test suite" ON)
# Off in the sanitizer build (.ci/sanitize): the tests that drive whole plans through the
# binary or the viewer, slow there, whose code the unit tests reach.
option(WENN_END_TO_END_TESTS "Build the end-to-end tests (plans, coordination cases, viewer)" ON)
# We always build where we run (setup.sh), so the sweep's kernels may use every vector
# unit of this machine's CPU.
option(WENN_NATIVE "Optimise for the CPU of the building machine" ON)
if(WENN_NATIVE)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()
option(WENN_BUILD_BENCH "Build the benchmarks" ON)
# Sanitizer builds (tools/ci/sanitize.sh): a -fsanitize= list such as
# "address,undefined", applied to everything we compile and link.
set(WENN_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
if(WENN_SANITIZE)
  add_compile_options(-fsanitize=${WENN_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${WENN_SANITIZE})
endif()
# libFuzzer targets for the readers (tests/fuzz/); clang only.
option(WENN_FUZZ "Build the libFuzzer targets (clang)" OFF)

# The steppers' parallel blocks (engine/src/execution.cpp): TBB in production; "std", a
# small pool of std::threads, for ThreadSanitizer, which cannot see into Debian's
# uninstrumented libtbb (.ci/tsan). A thread-sanitized build takes "std" unless told.
if(WENN_SANITIZE MATCHES "thread")
  set(wenn_default_backend std)
else()
  set(wenn_default_backend tbb)
endif()
set(WENN_PARALLEL_BACKEND ${wenn_default_backend} CACHE STRING "Parallel backend: tbb or std")
set_property(CACHE WENN_PARALLEL_BACKEND PROPERTY STRINGS tbb std)
if(NOT WENN_PARALLEL_BACKEND MATCHES "^(tbb|std)$")
  message(FATAL_ERROR "WENN_PARALLEL_BACKEND must be tbb or std, got '${WENN_PARALLEL_BACKEND}'")
endif()
if(WENN_PARALLEL_BACKEND STREQUAL "tbb")
  find_package(TBB REQUIRED)
else()
  find_package(Threads REQUIRED)
endif()
# The MPI build (`./setup.sh --mpi`, into build-mpi): a field split over MPI ranks
# (mpi/, wenn_mpi) and written by all of them into one file through parallel HDF5. Off by
# default: one machine, one process, no MPI at run time.
option(WENN_MPI "Build for MPI ranks: Open MPI and parallel HDF5 (libhdf5-openmpi-dev)" OFF)
if(WENN_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  # With both flavours installed FindHDF5 takes the serial one unless told
  # (DEPENDENCIES.md); pkg-config's hdf5.pc is not used.
  set(HDF5_PREFER_PARALLEL TRUE)
endif()
find_package(HDF5 REQUIRED COMPONENTS C)
if(WENN_MPI AND NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "WENN_MPI needs a parallel HDF5 (Debian: libhdf5-openmpi-dev); found a serial one")
endif()
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
# Debian's Python (with numpy, h5py, matplotlib), not the first python3 on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
# The Python module (python/) is left out of sanitizer builds: Debian's python3 does not
# load the sanitizer runtime first, and the code it shares with the command line is
# sanitized through the command line's tests.
option(WENN_BUILD_PYTHON "Build the Python module (pybind11-dev, python3-dev)" ON)
# (The MPI build leaves it out too: the module runs in one process.)
if(WENN_SANITIZE OR WENN_MPI)
  set(WENN_BUILD_PYTHON OFF)
endif()
if(WENN_BUILD_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
else()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
endif()
# OMPL is an independent reference for the Reeds-Shepp curves: only test_reeds_shepp
# and bench_reeds_shepp link it, never a library. libompl.so alone: Debian's
# omplConfig.cmake also names the unversioned Boost libraries, whose -dev packages
# libompl-dev does not pull in; libompl.so finds its own at run time.
option(WENN_WITH_OMPL "Check and time Reeds-Shepp curves against OMPL (libompl-dev)" ON)
if(WENN_WITH_OMPL)
  find_package(ompl REQUIRED)
  find_library(WENN_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} REQUIRED)
endif()

# Warnings apply to our targets only; third-party headers come in as SYSTEM.
add_library(wenn_warnings INTERFACE)
target_compile_options(wenn_warnings INTERFACE -Wall -Wextra)

# The Python module is a shared object that links the static libraries: they are
# position independent; the tests and benchmarks need not be.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(cmake/wenn_library.cmake)
add_subdirectory(engine)
add_subdirectory(runfile)
if(WENN_MPI)
  add_subdirectory(mpi)
endif()
add_subdirectory(models)
add_subdirectory(tools)
if(WENN_BUILD_PYTHON)
  add_subdirectory(python)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE OFF)

if(WENN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The benchmarks are configured but not in the default build (`--target benchmarks`, or
# one by name): the set-up and CI build only what runs and tests wenn.
if(WENN_BUILD_BENCH)
  add_subdirectory(bench EXCLUDE_FROM_ALL)
endif()

# `cmake --install` and `cpack -G DEB`: the command, the viewer, the libraries and the
# CMake package.
include(cmake/packaging.cmake)
