add_library(wenn_engine
  src/shape.cpp
  src/neighbourhood.cpp
  src/execution.cpp
  src/buffer.cpp
  src/field_meta.cpp
  src/h5_write.cpp
  src/bit_pack.cpp
  src/hyperslab.cpp
  src/writer_thread.cpp
  src/field_checks.cpp
  src/run_file_writer.cpp
  src/run_file_reader.cpp
  src/vlen_text.cpp
  src/run_file_check.cpp
  src/lz4_block_check.cpp
  src/replay.cpp
  src/stop_point.cpp
)
wenn_install_library(wenn_engine engine)
# spdlog for the writer thread's start, stall and finish (debug level); it stays out of
# the public headers, as TBB and HDF5 do.
target_link_libraries(wenn_engine
  PUBLIC $<BUILD_INTERFACE:wenn_warnings>
  PRIVATE hdf5::hdf5 spdlog::spdlog)
if(WENN_PARALLEL_BACKEND STREQUAL "std")
  target_link_libraries(wenn_engine PRIVATE Threads::Threads)
  target_compile_definitions(wenn_engine PRIVATE WENN_PARALLEL_STD=1)
else()
  target_link_libraries(wenn_engine PRIVATE TBB::tbb)
endif()
target_compile_definitions(wenn_engine PRIVATE WENN_VERSION="${PROJECT_VERSION}")
# An installed engine built with -march=native hands the flag to the programs that use it:
# they compile the steppers and the field (templates) themselves, and Eigen aligns the
# models' types by the vector units, so both sides of the link must agree. In this tree
# every target has the flag already.
if(WENN_NATIVE)
  target_compile_options(wenn_engine INTERFACE $<INSTALL_INTERFACE:-march=native>)
endif()
# In the fuzz build the engine's own edges guide libFuzzer (the run-file fuzzer's inputs
# are mostly refused inside run_file_check); the sanitizer runtime stubs the hooks in
# the other binaries.
if(WENN_FUZZ)
  target_compile_options(wenn_engine PRIVATE -fsanitize=fuzzer-no-link)
endif()
