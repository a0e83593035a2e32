"""Wavefront size against cycle for random obstacle densities of 0 to 40 %: how
obstacles break up and slow the wave. One figure.

    PYTHONPATH=build/python /usr/bin/python3 examples/dynamics.py --size 1024 --out dynamics.png
"""

import argparse

import matplotlib

matplotlib.use("Agg")  # a file, no display
import matplotlib.pyplot as plt
import numpy as np
import wenn


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=512, help="the square field's side, in cells")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="dynamics.png")
    args = ap.parse_args()

    rng = np.random.default_rng(args.seed)
    goal = (args.size // 2, args.size // 2)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for density in (0.0, 0.1, 0.2, 0.3, 0.4):
        occupancy = rng.random((args.size, args.size)) < density
        occupancy[goal] = False
        run = wenn.simulate(occupancy, goal)
        sizes = np.diff(run.offsets)  # wavefront k's size, from the engine's own log
        ax.plot(np.arange(1, len(sizes) + 1), sizes,
                label=f"{density:.0%} obstacles: {run.cycles} cycles, "
                      f"{run.active / occupancy.size:.0%} active")
        print(f"density {density:.0%}: {run.cycles} wavefronts, {run.active} neurons active")
    ax.set_xlabel("cycle")
    ax.set_ylabel("wavefront size (neurons)")
    ax.set_title(f"WENN wave on a {args.size} x {args.size} field, goal at the centre")
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"figure: {args.out}")


if __name__ == "__main__":
    main()
