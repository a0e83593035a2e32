add_library(wenn_engine
  src/shape.cpp
  src/neighbourhood.cpp
  src/execution.cpp
  src/buffer.cpp
  src/stop_point.cpp
  src/slab.cpp
)
wenn_install_library(wenn_engine engine)
# The engine is the field and its steppers only: the run file, and with it HDF5 and the
# writer thread's logging, is the library beside it (runfile/, wenn_runfile).
target_link_libraries(wenn_engine PUBLIC $<BUILD_INTERFACE:wenn_warnings>)
if(WENN_PARALLEL_BACKEND STREQUAL "std")
  target_link_libraries(wenn_engine PRIVATE Threads::Threads)
  target_compile_definitions(wenn_engine PRIVATE WENN_PARALLEL_STD=1)
else()
  target_link_libraries(wenn_engine PRIVATE TBB::tbb)
endif()
# An installed engine built with -march=native hands the flag to the programs that use it:
# they compile the steppers and the field (templates) themselves, and Eigen aligns the
# models' types by the vector units, so both sides of the link must agree. In this tree
# every target has the flag already.
if(WENN_NATIVE)
  target_compile_options(wenn_engine INTERFACE $<INSTALL_INTERFACE:-march=native>)
endif()
# In the fuzz build the engine's edges guide libFuzzer too (the run-file reader checks a
# field's grid through shape and neighbourhood); the sanitizer runtime stubs the hooks in
# the other binaries.
if(WENN_FUZZ)
  target_compile_options(wenn_engine PRIVATE -fsanitize=fuzzer-no-link)
endif()
