# A field over MPI ranks (docs/ARCHITECTURE.md, "Over several processes"): the
# communicator, the halo exchange and the slab run loop over the engine's part_stepper.
# Only in the MPI build (WENN_MPI); the engine itself knows no MPI.
add_library(wenn_mpi src/communicator.cpp)
wenn_install_library(wenn_mpi mpi)
target_link_libraries(wenn_mpi PUBLIC wenn_engine MPI::MPI_C $<BUILD_INTERFACE:wenn_warnings>)
# mpi.h is C: without these, Open MPI's header pulls in its long-removed C++ bindings.
target_compile_definitions(wenn_mpi PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
