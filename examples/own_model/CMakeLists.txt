# A neuron model of one's own on the installed wenn (docs/ARCHITECTURE.md, "A model of
# one's own"). Configure with the prefix wenn was installed to:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/that/prefix && cmake --build build
cmake_minimum_required(VERSION 3.20)
project(own_model LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

find_package(wenn 0.1 REQUIRED)

add_executable(own_model main.cpp)
target_compile_options(own_model PRIVATE -Wall -Wextra)
# The engine (the steppers and the field) and the run file beside it. A model that wants
# SAPF's set-up or the planners adds wenn::sapf, wenn::planning, ...
target_link_libraries(own_model PRIVATE wenn::engine wenn::runfile)
