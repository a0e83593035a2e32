#!/usr/bin/env bash
# The MPI build installed (`cmake --install`) into a fresh prefix: a project of its own
# finds it (find_package(wenn), which finds MPI and the parallel HDF5 for wenn::mpi),
# builds against wenn::mpi, and runs over 2 ranks.
#   install.sh BUILD_DIR CMAKE MPIEXEC
set -euo pipefail
build=$1 cmake=$2 mpiexec=$3
export OMPI_MCA_btl_vader_single_copy_mechanism=none
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$cmake" --install "$build" --prefix "$dir/prefix" >/dev/null
mkdir "$dir/own"
cat >"$dir/own/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(own_mpi CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(wenn REQUIRED)
add_executable(own main.cpp)
target_link_libraries(own PRIVATE wenn::mpi)
CMAKE
cat >"$dir/own/main.cpp" <<'CPP'
#include "wenn/mpi/communicator.hpp"
#include <cstdio>
int main(int argc, char** argv) {
  wenn::mpi::session s(argc, argv);
  const wenn::mpi::communicator c;
  std::printf("rank %d of %d, sum %lld\n", c.rank(), c.size(),
              static_cast<long long>(c.sum(c.rank() + 1)));
}
CPP
"$cmake" -S "$dir/own" -B "$dir/own/build" -DCMAKE_PREFIX_PATH="$dir/prefix" >"$dir/cfg.txt" 2>&1 ||
  { cat "$dir/cfg.txt"; exit 1; }
"$cmake" --build "$dir/own/build" >"$dir/build.txt" 2>&1 || { cat "$dir/build.txt"; exit 1; }
out=$("$mpiexec" -q --allow-run-as-root --oversubscribe -np 2 "$dir/own/build/own" | sort)
[ "$out" = "$(printf 'rank 0 of 2, sum 3\nrank 1 of 2, sum 3')" ] || { echo "install.sh: got: $out"; exit 1; }
