add_subdirectory(common)

# The `wenn` command line. Built at build/wenn so the README's commands stay short.
add_executable(wenn wenn/main.cpp wenn/simulate.cpp wenn/progress.cpp
  wenn/replay.cpp wenn/verify.cpp
  wenn/plan.cpp wenn/coordinate.cpp wenn/rs.cpp)
# The binary finds the viewer beside itself (plan.cpp, viewer_script): in the build tree
# through the link build/viewer, once installed in DATADIR/wenn/viewer.
set(wenn_viewer_dir ${CMAKE_INSTALL_DATADIR}/wenn/viewer)
file(RELATIVE_PATH wenn_viewer_from_bin /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${wenn_viewer_dir})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/viewer ${CMAKE_BINARY_DIR}/viewer SYMBOLIC)
target_compile_definitions(wenn PRIVATE WENN_VERSION="${PROJECT_VERSION}"
  WENN_VIEWER_FROM_BIN="${wenn_viewer_from_bin}")
target_link_libraries(wenn PRIVATE wenn_tools wenn_engine wenn_runfile wenn_sapf wenn_maps wenn_scenario wenn_planning wenn_coordination wenn_kinematics wenn_warnings CLI11::CLI11 spdlog::spdlog)
set_target_properties(wenn PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The MPI build: `mpirun -np K wenn simulate ...` splits the field over the ranks.
if(WENN_MPI)
  target_compile_definitions(wenn PRIVATE WENN_MPI=1)
  target_link_libraries(wenn PRIVATE wenn_mpi)
endif()

install(TARGETS wenn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(DIRECTORY viewer/ DESTINATION ${wenn_viewer_dir} COMPONENT runtime USE_SOURCE_PERMISSIONS
  PATTERN __pycache__ EXCLUDE PATTERN node_modules EXCLUDE)
# Of the replay page's npm packages (viewer/web, `npm ci` by setup.sh) only what the page
# loads: h5wasm's ES module build (4 MB) with its licence; puppeteer-core is for tests.
install(DIRECTORY viewer/web/node_modules/h5wasm/dist/esm
  DESTINATION ${wenn_viewer_dir}/web/node_modules/h5wasm/dist COMPONENT runtime OPTIONAL)
install(FILES viewer/web/node_modules/h5wasm/LICENSE.txt viewer/web/node_modules/h5wasm/package.json
  DESTINATION ${wenn_viewer_dir}/web/node_modules/h5wasm COMPONENT runtime OPTIONAL)
# `wenn-view`, the viewer as a command: a relative link, so the tree can move.
file(RELATIVE_PATH wenn_view_link /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${wenn_viewer_dir}/wenn_view.py)
file(CREATE_LINK ${wenn_view_link} ${CMAKE_CURRENT_BINARY_DIR}/wenn-view SYMBOLIC)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wenn-view DESTINATION ${CMAKE_INSTALL_BINDIR}
  COMPONENT runtime)
