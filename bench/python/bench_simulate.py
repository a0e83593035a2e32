"""Python against the command line on one large field (bench/README.md, "Python").

The same 4096 x 4096 map (10 % random obstacles, fixed seed) run by `wenn simulate
--mode event` and by wenn.simulate(mode="event"), with and without out=, in rounds
that alternate them, REPEATS rounds; prints the medians of the field time (the run
alone, as `wenn simulate` reports it) and of the wall time around the whole call, the
load average and the 2-thread compute ceiling (wenn_floor --ceiling) before and after.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_simulate.py build/wenn \\
        [--baseline DIR] [--repeats N]

--baseline DIR: another build's `wenn` binary and `python/` module (DIR/wenn,
DIR/python), timed in the same rounds as "base ...". Each Python run is a process of
its own (one module a process), which makes the occupancy again from the same seed.
"""

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

SIZE = 4096


def occupancy():
    import numpy as np
    rng = np.random.default_rng(1)
    occ = rng.random((SIZE, SIZE)) < 0.1
    goal = (SIZE // 2, SIZE // 2)
    occ[goal] = False
    return occ, goal


def worker(out):
    """One wenn.simulate in this process: prints field and wall seconds."""
    import wenn
    occ, goal = occupancy()
    kw = {"out": out} if out else {}
    t0 = time.perf_counter()
    run = wenn.simulate(occ, goal, mode="event", **kw)
    wall = time.perf_counter() - t0
    print(run.field_seconds, wall)


def ceiling(floor_bin):
    if not os.path.exists(floor_bin):
        return float("nan")
    r = subprocess.run([floor_bin, "--ceiling"], check=True, capture_output=True, text=True)
    return float(r.stdout.split()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("binary", nargs="?", default="build/wenn")
    ap.add_argument("--baseline", default="")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--worker", default=None, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.worker is not None:
        return worker(a.worker)

    build = os.path.dirname(os.path.abspath(a.binary))
    builds = {"": (a.binary, os.path.join(build, "python"))}
    if a.baseline:
        builds["base "] = (os.path.join(a.baseline, "wenn"), os.path.join(a.baseline, "python"))
    floor = os.path.join(build, "bench", "whole_process", "wenn_floor")
    occ, goal = occupancy()
    with tempfile.TemporaryDirectory() as tmp:
        map_path = os.path.join(tmp, "big.map")
        with open(map_path, "w") as f:
            f.write(f"type octile\nheight {SIZE}\nwidth {SIZE}\nmap\n")
            import numpy as np
            rows = np.where(occ.T, ord("@"), ord(".")).astype(np.uint8)
            for row in rows:
                f.write(row.tobytes().decode() + "\n")
        del occ
        out = os.path.join(tmp, "run.h5")
        t = {}
        loads = [os.getloadavg()[0]]
        ceilings = [ceiling(floor)]
        for rnd in range(a.repeats):
            # The order rotates, so no configuration always follows the same one.
            configs = [(p, what) for p in builds for what in ("cli", "py", "py out=")]
            k = rnd % len(configs)
            for prefix, what in configs[k:] + configs[:k]:
                binary, pypath = builds[prefix]
                if os.path.exists(out):
                    os.remove(out)
                if what == "cli":
                    t0 = time.perf_counter()
                    r = subprocess.run([binary, "simulate", "--map", map_path, "--goal",
                                        *map(str, goal), "--mode", "event", "--out", out],
                                       capture_output=True, text=True, check=True)
                    wall = time.perf_counter() - t0
                    field = float(re.search(r"wall time\s+([0-9.]+) s field", r.stdout)[1])
                else:
                    r = subprocess.run([sys.executable, os.path.abspath(__file__), "--worker",
                                        out if what == "py out=" else ""],
                                       capture_output=True, text=True, check=True,
                                       env={**os.environ, "PYTHONPATH": pypath})
                    field, wall = map(float, r.stdout.split())
                t.setdefault(prefix + what + " field", []).append(field)
                t.setdefault(prefix + what + " wall", []).append(wall)
            loads.append(os.getloadavg()[0])
        ceilings.append(ceiling(floor))
    print(f"{SIZE} x {SIZE}, 10 % obstacles, event stepper, {os.cpu_count()} cores, "
          f"medians of {a.repeats} rounds")
    print(f"  load average (1 min) {min(loads):.1f}-{max(loads):.1f}; compute ceiling 1->2 "
          f"threads {ceilings[0]:.2f}x before, {ceilings[1]:.2f}x after")
    for key, v in t.items():
        print(f"  {key:20s} {statistics.median(v):.3f} s   (min {min(v):.3f}, max {max(v):.3f})")
    for prefix in builds:
        cli_field = statistics.median(t[prefix + "cli field"])
        for what in ("py", "py out="):
            paired = [p / c for p, c in zip(t[prefix + what + " field"], t[prefix + "cli field"])]
            print(f"  {prefix}{what} field / {prefix}cli field = "
                  f"{statistics.median(t[prefix + what + ' field']) / cli_field:.3f} "
                  f"(median of per-round ratios {statistics.median(paired):.3f})")
    if a.baseline:
        # Paired by round: the ratio in each round, then its median.
        for what in ("cli", "py", "py out="):
            ratios = [n / b for n, b in zip(t[what + " field"], t["base " + what + " field"])]
            print(f"  {what} field / base {what} field, median of per-round ratios = "
                  f"{statistics.median(ratios):.3f}")


if __name__ == "__main__":
    main()
