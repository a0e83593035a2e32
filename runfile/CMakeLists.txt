# The run file (docs/RUN_FILE.md) beside the engine: its writer, reader, checks and
# replay. It links the engine publicly (its API names fields, shapes and wavefront sinks)
# and HDF5 and spdlog privately: no public header includes them.
add_library(wenn_runfile
  src/field_meta.cpp
  src/h5_write.cpp
  src/bit_pack.cpp
  src/hyperslab.cpp
  src/writer_thread.cpp
  src/field_checks.cpp
  src/run_file_writer.cpp
  src/field_writer.cpp
  src/run_file_reader.cpp
  src/vlen_text.cpp
  src/run_file_check.cpp
  src/run_file_check_groups.cpp
  src/run_file_check_headers.cpp
  src/run_file_check_messages.cpp
  src/run_file_check_chunks.cpp
  src/lz4_block_check.cpp
  src/replay.cpp
)
wenn_install_library(wenn_runfile runfile)
# spdlog for the writer thread's start, stall and finish (debug level).
target_link_libraries(wenn_runfile
  PUBLIC wenn_engine $<BUILD_INTERFACE:wenn_warnings>
  PRIVATE hdf5::hdf5 spdlog::spdlog)
target_compile_definitions(wenn_runfile PRIVATE WENN_VERSION="${PROJECT_VERSION}")
# In the fuzz build the run file's edges guide libFuzzer: the run-file fuzzer's inputs
# are mostly refused inside run_file_check.
if(WENN_FUZZ)
  target_compile_options(wenn_runfile PRIVATE -fsanitize=fuzzer-no-link)
endif()
# The MPI build: the run file written by every rank at once (parallel_writer.hpp, in a
# folder of its own so that the default build neither sees nor installs it).
if(WENN_MPI)
  target_sources(wenn_runfile PRIVATE src/parallel_writer.cpp)
  target_link_libraries(wenn_runfile PUBLIC wenn_mpi)
  target_include_directories(wenn_runfile PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include_mpi>)
  install(DIRECTORY include_mpi/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development
    FILES_MATCHING PATTERN "*.hpp")
endif()
