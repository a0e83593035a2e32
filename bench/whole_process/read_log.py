#!/usr/bin/python3
"""Time reading the wavefront log of run files with h5py (bench/README.md).

    /usr/bin/python3 bench/whole_process/read_log.py [--reps 7] RUN.h5 [RUN.h5 ...]

In rounds whose order rotates, reads each file's fields/map/wavefronts/neurons and
offsets whole (decompressing them if they are compressed; from the page cache, as the
files were just written or read) and prints each file's median and spread, its size
and the log's bytes as stored.
"""
import argparse
import os
import statistics
import sys
import time

import h5py


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    times = {p: [] for p in a.files}
    for r in range(a.reps):
        order = a.files[r % len(a.files):] + a.files[:r % len(a.files)]
        for p in order:
            t0 = time.perf_counter()
            with h5py.File(p, "r") as f:
                n = f["fields/map/wavefronts/neurons"][...]
                o = f["fields/map/wavefronts/offsets"][...]
            times[p].append(time.perf_counter() - t0)
            assert o[-1] == len(n)
    load = os.getloadavg()
    print(f"{a.reps} rounds, load {load[0]:.2f}")
    for p in a.files:
        with h5py.File(p, "r") as f:
            stored = sum(f[f"fields/map/wavefronts/{d}"].id.get_storage_size()
                         for d in ("neurons", "offsets"))
        v = sorted(times[p])
        print(f"  {p}: median {statistics.median(v):.3f} s (min {v[0]:.3f}, max {v[-1]:.3f}),"
              f" file {os.path.getsize(p) / 1e6:.1f} MB, log stored {stored / 1e6:.1f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
