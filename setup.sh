#!/usr/bin/env bash
# Installs the Debian packages wenn needs (only those missing, so a second run is
# quick), then configures and builds into ./build. Safe to run again at any time.
#
# `./setup.sh --mpi` does the same for the MPI build instead (docs/ARCHITECTURE.md, "Over
# several processes"): Open MPI and parallel HDF5 as well, built into ./build-mpi.
set -euo pipefail
cd "$(dirname "$0")"
mpi=0
case "${1:-}" in
"") ;;
--mpi) mpi=1 ;;
*)
  echo "setup.sh: unknown option '$1', expected none or --mpi" >&2
  exit 2
  ;;
esac

packages=(
  build-essential cmake pkg-config
  libtbb-dev libeigen3-dev libhdf5-dev hdf5-tools hdf5-filter-plugin libspdlog-dev libfmt-dev
  libcli11-dev
  liblz4-dev # tests only: the LZ4 block check is tested against liblz4
  nlohmann-json3-dev libboost-dev libgtest-dev libgmock-dev libbenchmark-dev libompl-dev
  python3-h5py python3-numpy python3-matplotlib python3-dev pybind11-dev python3-pytest
  chromium # tests only: the replay page's tests drive Debian's browser, headless
)
# The MPI build's: Open MPI (mpirun) and HDF5's openmpi flavour, beside the serial one.
if [ "$mpi" -eq 1 ]; then
  packages+=(libopenmpi-dev openmpi-bin libhdf5-openmpi-dev)
fi
# node and npm for the replay page's packages (h5wasm; puppeteer-core for its tests):
# Debian's, unless a node is there already (one from elsewhere brings its own npm).
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The replay page's npm packages, exactly as package-lock.json pins them, again only when
# the lock file changed. No install scripts run, and puppeteer-core fetches no browser:
# the tests use /usr/bin/chromium.
web=tools/viewer/web
if [ ! -f "$web/node_modules/.package-lock.json" ] || [ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; then
  echo "setup: npm ci in $web"
  (cd "$web" && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
fi

build_type=${WENN_BUILD_TYPE:-Release}
if [ "$mpi" -eq 1 ]; then
  # What runs over MPI ranks and its tests (tests/mpi); the benchmarks, the Python
  # module and OMPL stay in the default build.
  cmake -S . -B build-mpi -DCMAKE_BUILD_TYPE="$build_type" -DPython3_EXECUTABLE=/usr/bin/python3 \
    -DWENN_MPI=ON -DWENN_BUILD_BENCH=OFF -DWENN_WITH_OMPL=OFF -DWENN_END_TO_END_TESTS=OFF >/dev/null
  cmake --build build-mpi -j"$(nproc)"
  exit 0
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE="$build_type" -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
cmake --build build -j"$(nproc)"
