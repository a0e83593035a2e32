add_library(wenn_engine
  src/shape.cpp
  src/neighbourhood.cpp
  src/execution.cpp
  src/buffer.cpp
  src/run_file.cpp
  src/replay.cpp
)
target_include_directories(wenn_engine PUBLIC include)
target_link_libraries(wenn_engine
  PUBLIC wenn_warnings
  PRIVATE TBB::tbb hdf5::hdf5)
target_compile_definitions(wenn_engine PRIVATE WENN_VERSION="${PROJECT_VERSION}")
