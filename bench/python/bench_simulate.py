"""Python against the command line on one large field (bench/README.md, "Python").

The same 4096 x 4096 map (10 % random obstacles, fixed seed) run by `wenn simulate
--mode event` and by wenn.simulate(mode="event"), with and without out=, alternating,
REPEATS times each; prints the medians of the field time (the run alone, as `wenn
simulate` reports it) and of the wall time around the whole call.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_simulate.py build/wenn
"""

import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import wenn

SIZE = 4096
REPEATS = 5


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/wenn"
    rng = np.random.default_rng(1)
    occ = rng.random((SIZE, SIZE)) < 0.1
    goal = (SIZE // 2, SIZE // 2)
    occ[goal] = False
    with tempfile.TemporaryDirectory() as tmp:
        map_path = os.path.join(tmp, "big.map")
        with open(map_path, "w") as f:
            f.write(f"type octile\nheight {SIZE}\nwidth {SIZE}\nmap\n")
            rows = np.where(occ.T, ord("@"), ord(".")).astype(np.uint8)
            for row in rows:
                f.write(row.tobytes().decode() + "\n")
        out = os.path.join(tmp, "run.h5")
        t = {k: [] for k in ("cli field", "cli wall", "py field", "py wall",
                             "py out= field", "py out= wall")}
        for _ in range(REPEATS):
            t0 = time.perf_counter()
            r = subprocess.run([binary, "simulate", "--map", map_path, "--goal", *map(str, goal),
                                "--mode", "event", "--out", out], capture_output=True, text=True,
                               check=True)
            t["cli wall"].append(time.perf_counter() - t0)
            t["cli field"].append(float(re.search(r"wall time\s+([0-9.]+) s field", r.stdout)[1]))
            t0 = time.perf_counter()
            run = wenn.simulate(occ, goal, mode="event")
            t["py wall"].append(time.perf_counter() - t0)
            t["py field"].append(run.field_seconds)
            del run
            t0 = time.perf_counter()
            run = wenn.simulate(occ, goal, mode="event", out=out)
            t["py out= wall"].append(time.perf_counter() - t0)
            t["py out= field"].append(run.field_seconds)
            del run
    print(f"{SIZE} x {SIZE}, 10 % obstacles, event stepper, {os.cpu_count()} cores, "
          f"medians of {REPEATS}")
    for k, v in t.items():
        print(f"  {k:14s} {statistics.median(v):.3f} s   (min {min(v):.3f}, max {max(v):.3f})")
    cli_field = statistics.median(t["cli field"])
    for k in ("py field", "py out= field"):
        print(f"  {k} / cli field = {statistics.median(t[k]) / cli_field:.3f}")


if __name__ == "__main__":
    main()
