# The MPI build tests what it adds, over MPI ranks; the default build tests the rest.
if(WENN_MPI)
  add_subdirectory(mpi)
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per component, mirroring the sources.
function(wenn_test name src)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE GTest::gtest_main wenn_warnings ${ARGN})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

wenn_test(test_shape engine/test_shape.cpp wenn_engine)
wenn_test(test_neighbourhood engine/test_neighbourhood.cpp wenn_engine)
wenn_test(test_execution engine/test_execution.cpp wenn_engine)
wenn_test(test_buffer engine/test_buffer.cpp wenn_engine)
wenn_test(test_steppers engine/test_steppers.cpp wenn_engine wenn_sapf)
wenn_test(test_block_partition engine/test_block_partition.cpp wenn_engine)
wenn_test(test_scan_weights engine/test_scan_weights.cpp wenn_engine)
wenn_test(test_parts engine/test_parts.cpp wenn_engine wenn_sapf)
# The run file (runfile/, wenn_runfile). hdf5 directly: the test writes text as older
# wenn did, damages files, and looks at the types the writer stored, as h5py and h5dump
# see them.
wenn_test(test_run_file runfile/test_run_file.cpp wenn_runfile wenn_sapf hdf5::hdf5)
target_compile_definitions(test_run_file PRIVATE WENN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The metadata check before libhdf5 (run_file_check.hpp). hdf5 directly: the test finds
# where each dataset's data lies, to damage the metadata around it.
wenn_test(test_run_file_check runfile/test_run_file_check.cpp wenn_runfile wenn_sapf hdf5::hdf5)
target_compile_definitions(test_run_file_check PRIVATE WENN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wenn_test(test_replay runfile/test_replay.cpp wenn_runfile wenn_sapf)
# The LZ4 block check against liblz4 itself, where its headers are installed (setup.sh
# installs liblz4-dev): liblz4 is the test's reference, never linked into wenn.
find_path(WENN_LZ4_INCLUDE lz4.h)
find_library(WENN_LZ4_LIBRARY lz4)
if(WENN_LZ4_INCLUDE AND WENN_LZ4_LIBRARY)
  wenn_test(test_lz4_block_check runfile/test_lz4_block_check.cpp wenn_runfile ${WENN_LZ4_LIBRARY})
  target_include_directories(test_lz4_block_check PRIVATE
    ${PROJECT_SOURCE_DIR}/runfile/src ${WENN_LZ4_INCLUDE})
endif()
# Run files of older formats (version 1, and 2 with a deflated occupancy), kept to prove
# the readers still read them.
foreach(t test_run_file test_replay)
  target_compile_definitions(${t} PRIVATE WENN_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/runfile/fixtures")
endforeach()
# The writer thread is private to the run file: the test reaches into runfile/src for it.
wenn_test(test_writer_thread runfile/test_writer_thread.cpp wenn_runfile)
target_include_directories(test_writer_thread PRIVATE ${PROJECT_SOURCE_DIR}/runfile/src)
wenn_test(test_sapf models/sapf/test_sapf.cpp wenn_sapf)
wenn_test(test_map_io models/maps/test_map_io.cpp wenn_maps)
# Tests that run the `wenn` binary (tools/cli_harness.hpp).
function(wenn_cli_test name src)
  wenn_test(${name} ${src} ${ARGN})
  target_compile_definitions(${name} PRIVATE
    WENN_BINARY="$<TARGET_FILE:wenn>" WENN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} wenn)
endfunction()
wenn_cli_test(test_simulate_cli tools/test_simulate_cli.cpp wenn_runfile wenn_sapf wenn_maps)
# hdf5 directly: the test writes a foreign file and one of another format version.
wenn_cli_test(test_replay_cli tools/test_replay_cli.cpp wenn_runfile hdf5::hdf5)
if(WENN_END_TO_END_TESTS)
  wenn_cli_test(test_plan_cli tools/test_plan_cli.cpp wenn_scenario wenn_planning wenn_tools)
endif()
wenn_cli_test(test_bad_inputs tools/test_bad_inputs.cpp)
if(WENN_END_TO_END_TESTS)
  wenn_cli_test(test_coordinate_cli tools/test_coordinate_cli.cpp wenn_tools wenn_geometry)
endif()
wenn_cli_test(test_run_file_safety tools/test_run_file_safety.cpp wenn_runfile)

wenn_test(test_holonomic models/planning/test_holonomic.cpp wenn_scenario)
wenn_test(test_scenario models/scenario/test_scenario.cpp wenn_scenario)
# wenn_geometry's topics in one binary (polygons and C-obstacles, the convex
# decomposition, the raster and the protective layer), sharing geometry_harness.hpp.
wenn_test(test_geometry models/geometry/test_geometry.cpp wenn_geometry)
target_sources(test_geometry PRIVATE models/geometry/test_convex_pieces.cpp
  models/geometry/test_cspace.cpp)

if(WENN_END_TO_END_TESTS)
  # The h5py example of docs/RUN_FILE.md, run as written on a fresh run file.
  add_test(NAME run_file_doc_example
    COMMAND sh -c "$<TARGET_FILE:wenn> simulate --map ${PROJECT_SOURCE_DIR}/scenarios/maps/default.map --goal 8 8 --out ${CMAKE_CURRENT_BINARY_DIR}/doc_example.h5 > /dev/null && ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/run_doc_example.py ${PROJECT_SOURCE_DIR}/docs/RUN_FILE.md ${CMAKE_CURRENT_BINARY_DIR}/doc_example.h5")
  # The viewer's tests in three shards (about a minute each), started before the rest
  # (COST): on a fresh build ctest knows no timings and would start them last, alone.
  foreach(shard 0 1 2)
    add_test(NAME viewer.${shard} COMMAND ${Python3_EXECUTABLE}
      ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_viewer.py $<TARGET_FILE:wenn> ${PROJECT_SOURCE_DIR}
      --shard ${shard}/3)
    set_tests_properties(viewer.${shard} PROPERTIES COST 1000)
  endforeach()
  # What is installed (tests/tools/test_install.py): `cmake --install` into a fresh
  # temporary prefix, examples/own_model built against it with find_package(wenn) and
  # run; and `cpack -G DEB`, the packages unpacked with dpkg -x and run from there. Each
  # works in a temporary folder of its own; about 20 s and 12 s.
  add_test(NAME install_own_model COMMAND ${Python3_EXECUTABLE}
    ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_install.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    ${CMAKE_COMMAND})
  add_test(NAME debian_package COMMAND ${Python3_EXECUTABLE}
    ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_debian_package.py ${CMAKE_BINARY_DIR}
    ${PROJECT_SOURCE_DIR} ${CMAKE_CPACK_COMMAND})
  # The replay page (tools/viewer/web) in Debian's chromium, headless, through
  # puppeteer-core: node, chromium and the page's npm packages come from setup.sh.
  find_program(WENN_NODE node)
  if(NOT WENN_NODE)
    set(WENN_NODE node) # fails when run, naming what is missing: setup.sh installs it
  endif()
  add_test(NAME replay_page COMMAND ${WENN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_replay_page.mjs
    $<TARGET_FILE:wenn> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/replay_page)
  set_tests_properties(replay_page PROPERTIES COST 900)
endif()

wenn_test(test_reeds_shepp models/kinematics/test_reeds_shepp.cpp wenn_kinematics wenn_engine)
if(WENN_WITH_OMPL)
  target_include_directories(test_reeds_shepp SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(test_reeds_shepp PRIVATE ${WENN_OMPL_LIBRARY})
  target_compile_definitions(test_reeds_shepp PRIVATE WENN_HAVE_OMPL)
endif()
find_package(nlohmann_json REQUIRED)
wenn_cli_test(test_rs_cli tools/test_rs_cli.cpp wenn_kinematics nlohmann_json::nlohmann_json)
wenn_test(test_carlike models/planning/test_carlike.cpp wenn_scenario)
target_compile_definitions(test_carlike PRIVATE WENN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(fuzz)
wenn_test(test_coordination models/coordination/test_coordination.cpp wenn_coordination wenn_sapf)
wenn_test(test_schedule_slabs models/coordination/test_schedule_slabs.cpp wenn_coordination wenn_sapf)
# Cases 5-8 end to end (about 10 s each).
if(WENN_END_TO_END_TESTS)
  wenn_test(test_coordination_cases models/coordination/test_cases.cpp wenn_coordination wenn_scenario)
  target_compile_definitions(test_coordination_cases PRIVATE WENN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(TARGET wenn_python)
  # The Python module (python/): pytest with Debian's Python, one ctest test per file so
  # that -j2 runs them side by side. They import the module from build/python and run the
  # `wenn` binary to compare with.
  # python_interrupts holds test_simulate.py's Ctrl-C tests alone, so that .ci/races can
  # repeat them without the rest of the file.
  set(python_simulate_args -k "not keyboard_interrupt and not ctrl_c")
  set(python_interrupts_args -k "keyboard_interrupt or ctrl_c")
  set(python_interrupts_file simulate)
  foreach(part simulate interrupts run_file plan module compression)
    set(file ${part})
    if(DEFINED python_${part}_file)
      set(file ${python_${part}_file})
    endif()
    add_test(NAME python_${part} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${python_${part}_args} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${file}.py)
    set_tests_properties(python_${part} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;WENN_BINARY=$<TARGET_FILE:wenn>;WENN_SOURCE_DIR=${PROJECT_SOURCE_DIR};WENN_BUILD_DIR=${CMAKE_BINARY_DIR}")
  endforeach()
  add_test(NAME example_dynamics COMMAND ${Python3_EXECUTABLE}
    ${PROJECT_SOURCE_DIR}/examples/dynamics.py --size 64 --out ${CMAKE_CURRENT_BINARY_DIR}/dynamics.png)
  set_tests_properties(example_dynamics PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()
