#!/usr/bin/python3
"""The whole process of `wenn simulate` against its floor (bench/README.md).

    /usr/bin/python3 bench/whole_process/run.py [--build build] [--side 4096]
        [--density 0.2] [--reps 7] [--out DIR] [--extra 'wenn simulate options']
        [--variant NAME='more options' ...]

Makes a SIDE x SIDE binary PGM with DENSITY random obstacles (numpy, seed 1; the goal is
the centre, cleared), then runs, in rounds whose order rotates, each of:
  floor         wenn_floor: read the PGM, queue BFS, write order/offsets/activations raw
  floor-noout   the same without writing
  wenn-t1/t2    wenn simulate --mode event --threads 1 / 2 --out DIR/run.h5
  base-t1/t2    the same with --baseline's binary, if given
  NAME-t1/t2    the same with each --variant's options added (e.g. lz4='--compress lz4'),
                into a file of its own, so that its size is reported too
timing each whole process (fork to exit) by the wall clock. Outputs are deleted before
each run, outside the timing, so no run pays for freeing another's pages. Prints each
command's median and spread, the ratios of medians against the floor, the output sizes,
and the 2-thread compute ceiling measured before and after; also writes DIR/times.csv.
For each wenn command it also reports the median of its own "wall time ... s field" (the
engine's run(), from its summary) against the floor's whole process: what is left for
everything around run() if wenn is to stay within a ratio of the floor.
"""
import argparse
import os
import random
import shlex
import statistics
import subprocess
import sys
import time

import numpy as np


def make_map(path, side, density):
    rng = np.random.default_rng(1)
    img = np.where(rng.random((side, side)) < density, 0, 255).astype(np.uint8)
    c = side // 2
    img[c, c] = 255  # the goal, row c, column c
    with open(path, "wb") as f:
        f.write(f"P5\n{side} {side}\n255\n".encode())
        f.write(img.tobytes())
    return c, c


def ceiling(floor_bin):
    out = subprocess.run([floor_bin, "--ceiling"], check=True, capture_output=True, text=True)
    return float(out.stdout.split()[-1]), out.stdout.strip()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--side", type=int, default=4096)
    ap.add_argument("--density", type=float, default=0.2)
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--out", default="/tmp/wenn_whole_process")
    ap.add_argument("--extra", default="", help="more options for every wenn simulate")
    ap.add_argument("--only", default="", help="comma-separated subset of the commands")
    ap.add_argument("--baseline", default="",
                    help="another wenn binary (e.g. a copy of an older build), timed alongside"
                         " as base-t1 and base-t2")
    ap.add_argument("--variant", action="append", default=[],
                    help="NAME='options': wenn simulate with these options too, timed in the"
                         " same rounds as NAME-t1 and NAME-t2")
    a = ap.parse_args()

    os.makedirs(a.out, exist_ok=True)
    pgm = os.path.join(a.out, f"map{a.side}_{int(a.density * 100)}.pgm")
    gx, gy = make_map(pgm, a.side, a.density)
    wenn = os.path.join(a.build, "wenn")
    floor = os.path.join(a.build, "bench", "whole_process", "wenn_floor")
    raw = os.path.join(a.out, "floor.raw")
    h5 = os.path.join(a.out, "run.h5")
    extra = shlex.split(a.extra)

    def sim(threads, binary=wenn, out=h5, more=()):
        return [binary, "simulate", "--map", pgm, "--goal", str(gx), str(gy), "--mode", "event",
                "--threads", str(threads), "--out", out] + extra + list(more)

    commands = {
        "floor": ([floor, pgm, str(gx), str(gy), raw], raw),
        "floor-noout": ([floor, "--no-output", pgm, str(gx), str(gy)], None),
        "wenn-t1": (sim(1), h5),
        "wenn-t2": (sim(2), h5),
    }
    if a.baseline:
        commands["base-t1"] = (sim(1, a.baseline), h5)
        commands["base-t2"] = (sim(2, a.baseline), h5)
    for v in a.variant:
        name, _, opts = v.partition("=")
        out = os.path.join(a.out, f"{name}.h5")
        for t in (1, 2):
            commands[f"{name}-t{t}"] = (sim(t, out=out, more=shlex.split(opts)), out)
    if a.only:
        commands = {k: v for k, v in commands.items() if k in a.only.split(",")}
    names = list(commands)
    times = {k: [] for k in names}
    field = {k: [] for k in names if not k.startswith("floor")}
    sizes = {}

    c0, c0_text = ceiling(floor)
    load0 = os.getloadavg()
    for r in range(a.reps):
        # A fresh order every round (seeded, so reruns repeat it): with a rotation each
        # command always ran right after the same one, and wenn-t1, after floor-noout,
        # timed 0.2 s slower than the same binary as base-t1.
        order = random.Random(r).sample(names, len(names))
        for k in order:
            cmd, out = commands[k]
            if out and os.path.exists(out):
                os.remove(out)
            os.sync()  # the last command's output written back, outside the timing
            t0 = time.perf_counter()
            done = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, text=True)
            times[k].append(time.perf_counter() - t0)
            if k in field:
                # "  wall time    X s field, Y s with the run file"
                line = next(l for l in done.stdout.splitlines() if "wall time" in l)
                field[k].append(float(line.split()[2]))
            if out:
                sizes[k] = os.path.getsize(out)
        print(f"round {r + 1}/{a.reps}: " +
              ", ".join(f"{k} {times[k][-1]:.3f} s" for k in names), flush=True)
    c1, c1_text = ceiling(floor)
    load1 = os.getloadavg()

    with open(os.path.join(a.out, "times.csv"), "w") as f:
        f.write("command,rep,seconds\n")
        for k in names:
            for i, t in enumerate(times[k]):
                f.write(f"{k},{i},{t:.6f}\n")

    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"\n{a.side} x {a.side}, {a.density:.0%} obstacles, {a.reps} rounds, "
          f"load {load0[0]:.2f} -> {load1[0]:.2f}")
    print(f"compute ceiling 1->2 threads: {c0:.2f}x before, {c1:.2f}x after")
    for k in names:
        v = sorted(times[k])
        size = f", output {sizes[k] / 1e6:.1f} MB" if k in sizes else ""
        print(f"  {k:12s} median {med[k]:.3f} s (min {v[0]:.3f}, max {v[-1]:.3f}){size}")
    if "floor" in med:
        for k in names:
            if not k.startswith("floor"):
                print(f"  {k} / floor = {med[k] / med['floor']:.2f}x")
        for k in field:
            f = statistics.median(field[k])
            print(f"  {k} run() alone median {f:.3f} s = {f / med['floor']:.2f}x the floor's "
                  f"whole process")
    return 0


if __name__ == "__main__":
    sys.exit(main())
