#!/usr/bin/python3
"""Writes the coordination scale scenarios of issue 25 into scenarios/:

  scale4.ws        4 squares of side 5 (the thesis's size), paths of 120-141 units, all
                   crossing near the middle of an open room
  ring10.ws        10 squares of side 5 on a circle, each going to the next one's start
                   (the thesis's cases 5-8 scaled up): one group of ten
  warehouse100.ws  100 squares of side 2 in a room of 28 shelves, crossing at the 40
                   crossings of its aisles in small groups

Run from the repository: /usr/bin/python3 bench/coordination_scale/make_scenarios.py
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "..", "scenarios")


def square(side):
    h = side / 2
    return [(h, -h), (h, h), (-h, h), (-h, -h)]


def write(name, comment, workspace, obstacles, robots, starts, goals, settings):
    lines = ["# " + l for l in comment.strip().splitlines()]
    lines += ["Workspace:", f"{workspace[0]} {workspace[1]}", f"{workspace[2]} {workspace[3]}"]
    lines += ["Obstacles:", str(len(obstacles))]
    for i, rect in enumerate(obstacles):
        lines.append(f"Rectangle - shelf {i + 1}")
        lines += [f"{x:g} {y:g}" for x, y in rect]
    lines += ["Robot:", str(len(robots))]
    for i, poly in enumerate(robots):
        lines.append(f"Rectangle - robot {i + 1}")
        lines += [f"{x:g} {y:g}" for x, y in poly]
    lines += ["Start:"] + [f"{x:g} {y:g} {t:g}" for x, y, t in starts]
    lines += ["Goal:"] + [f"{x:g} {y:g} {t:g}" for x, y, t in goals]
    lines += ["Settings:"] + settings
    with open(os.path.join(OUT, name), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("wrote", os.path.join("scenarios", name))


def scale4():
    starts = [(10, 75, 0), (75, 10, 90), (20, 25, 45), (25, 125, -45)]
    goals = [(130, 75, 0), (75, 130, 90), (120, 125, 45), (125, 30, -45)]
    write("scale4.ws", """
Four square robots of side 5, the thesis's size (section 5.3), whose paths of 120 to
141 units all cross near the middle of an open room: one group of four (issue 25's
first scale target), coordinated with fine cells where the robots can meet.""",
          (0, 150, 0, 150), [], [square(5)] * 4, starts, goals,
          ["resolution 1", "orientations 1", "neighbourhood 2", "protective_layer 1",
           "coordination polygons"])


def ring10():
    n, r, cx, cy = 10, 40, 60, 60
    pts = [(cx + r * math.cos(2 * math.pi * i / n), cy + r * math.sin(2 * math.pi * i / n))
           for i in range(n)]
    starts = [(round(x, 3), round(y, 3), 0) for x, y in pts]
    goals = [starts[(i + 1) % n] for i in range(n)]
    write("ring10.ws", """
Ten square robots of side 5 on a circle of radius 40, each going to the next one's
start, as in the thesis's cases 5-8 (section 5.3.1) with ten: every robot meets the
ones before and after it, so all ten are one group, a 10-D coordination space.""",
          (0, 120, 0, 120), [], [square(5)] * n, starts, goals,
          ["resolution 1", "orientations 1", "neighbourhood 2", "protective_layer 1",
           "coordination polygons"])


def warehouse100():
    cols, rows, pitch, first = 8, 5, 20, 15
    xs = [first + pitch * i for i in range(cols)]
    ys = [first + pitch * j for j in range(rows)]
    shelves = []
    for x in xs[:-1]:
        for y in ys[:-1]:
            shelves.append([(x + 5, y + 5), (x + 15, y + 5), (x + 15, y + 15), (x + 5, y + 15)])
    starts, goals = [], []
    for j, y in enumerate(ys):
        for i, x in enumerate(xs):
            # Eastward in the lower lane, northward in the left lane; at every other
            # crossing a third robot, westward in the upper lane or southward in the right.
            starts.append((x - 8, y - 1.5, 0)), goals.append((x + 8, y - 1.5, 0))
            starts.append((x - 1.5, y - 8, 0)), goals.append((x - 1.5, y + 8, 0))
            if (i + j) % 2 == 0 and j % 2 == 0:
                starts.append((x + 8, y + 1.5, 0)), goals.append((x - 8, y + 1.5, 0))
            elif (i + j) % 2 == 0:
                starts.append((x + 1.5, y + 8, 0)), goals.append((x + 1.5, y - 8, 0))
    assert len(starts) == 100, len(starts)
    write("warehouse100.ws", f"""
A warehouse-like room: {len(shelves)} shelves of 10 x 10 in rows, aisles 10 wide between
them, and 100 square robots of side 2 each crossing one of the aisles' 40 crossings,
two or three at a crossing: small groups that meet there and nowhere else.""",
          (0, 170, 0, 110), shelves, [square(2)] * 100, starts, goals,
          ["resolution 1", "orientations 1", "neighbourhood 2", "protective_layer 1",
           "coordination polygons"])


if __name__ == "__main__":
    scale4()
    ring10()
    warehouse100()
