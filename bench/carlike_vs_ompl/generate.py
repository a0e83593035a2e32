#!/usr/bin/python3
"""Writes the 20 random car-like scenarios of the benchmark against OMPL (README.md).

Each is a 32 x 18 room crossed by two or three walls of rectangles, each wall with one
gap of 2.25 to 3 robot widths at a random height, so the car must pass every gap and turn
between them; case 4's car (1.96 x 0.96, reference point at its centre), turning radius 1,
36 orientations at resolution 0.5, protective layer 0, start left of the first wall and
goal right of the last, both at random headings. 2.25 robot widths is the narrowest gap
through which wenn's grid (cells free only when the robot is free over the whole cell box)
has a holonomic path wherever the gap lies relative to the cells: with protective layer 1
that takes 3.25 to 3.5 widths (README.md).
Scenario k comes from random.Random(k) alone (k = 1 .. 20), so the files are the same on
every machine and Python 3 version.

    /usr/bin/python3 bench/carlike_vs_ompl/generate.py FOLDER
"""

import os
import random
import sys

WIDTH, HEIGHT = 32.0, 18.0
ROBOT_LENGTH, ROBOT_WIDTH = 1.96, 0.96
# Start and goal keep this much room from walls and border: more than the robot's reach
# (half its diagonal, 1.09) plus a cell box, so both are free cells at any heading.
MARGIN = 2.0
SEEDS = range(1, 21)


def rectangle(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def scenario(seed):
    rng = random.Random(seed)
    walls = rng.choice([2, 3])
    # Walls at even spacing, each moved by up to a fifth of the spacing.
    spacing = WIDTH / (walls + 1)
    obstacles, lines, xs = [], [], []
    for w in range(walls):
        thickness = round(rng.uniform(0.5, 1.5), 2)
        x0 = round(spacing * (w + 1) + rng.uniform(-0.2, 0.2) * spacing - thickness / 2, 2)
        x1 = round(x0 + thickness, 2)
        gap = round(rng.uniform(2.25, 3.0) * ROBOT_WIDTH, 2)
        y0 = round(rng.uniform(2.0, HEIGHT - 2.0 - gap), 2)
        y1 = round(y0 + gap, 2)
        xs.append((x0, x1))
        obstacles.append(rectangle(x0, 0.0, x1, y0))
        obstacles.append(rectangle(x0, y1, x1, HEIGHT))
        lines.append(f"wall {w + 1}: x {x0}..{x1}, gap y {y0}..{y1} "
                     f"({gap / ROBOT_WIDTH:.2f} robot widths)")
    start = (round(rng.uniform(MARGIN, xs[0][0] - MARGIN), 2),
             round(rng.uniform(MARGIN, HEIGHT - MARGIN), 2), rng.randrange(0, 360, 10))
    goal = (round(rng.uniform(xs[-1][1] + MARGIN, WIDTH - MARGIN), 2),
            round(rng.uniform(MARGIN, HEIGHT - MARGIN), 2), rng.randrange(0, 360, 10))

    out = [f"# Random car-like scenario {seed} (bench/carlike_vs_ompl/generate.py, "
           f"random.Random({seed})): {walls} walls, each with one gap."]
    out += [f"# {line}" for line in lines]
    out += ["Workspace:", f"0.0 {WIDTH}", f"0.0 {HEIGHT}", "Obstacles:", str(len(obstacles))]
    for o in obstacles:
        out.append("Rectangle")
        out += [f"{x:g} {y:g}" for x, y in o]
    hl, hw = ROBOT_LENGTH / 2, ROBOT_WIDTH / 2
    out += ["Robot:", "1", "Rectangle",
            f"{hl:g} {-hw:g}", f"{hl:g} {hw:g}", f"{-hl:g} {hw:g}", f"{-hl:g} {-hw:g}"]
    out += ["Start:", f"{start[0]:g} {start[1]:g} {start[2]}",
            "Goal:", f"{goal[0]:g} {goal[1]:g} {goal[2]}"]
    out += ["Settings:", "resolution 0.5", "orientations 36", "neighbourhood 2",
            "protective_layer 0", "turning_radius 1.0", "kinematics carlike",
            "shortcut_iterations 200", "seed 1"]
    return "\n".join(out) + "\n"


def main():
    if len(sys.argv) != 2:
        sys.stderr.write("usage: generate.py FOLDER\n")
        sys.exit(2)
    folder = sys.argv[1]
    os.makedirs(folder, exist_ok=True)
    for seed in SEEDS:
        with open(os.path.join(folder, f"random{seed:02d}.ws"), "w") as f:
            f.write(scenario(seed))


if __name__ == "__main__":
    main()
