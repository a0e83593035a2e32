#!/usr/bin/python3
"""Tests of tools/viewer/wenn_view.py, the run-file viewer.

Usage: /usr/bin/python3 test_viewer.py WENN_BINARY SOURCE_DIR [--shard I/N | unittest options]

Two planning-like run files are made here with h5py exactly as docs/RUN_FILE.md lays
them out (`wenn plan` does not exist yet): a 2-D one (a rectangular robot translating
at a fixed orientation, thesis Case 2) and a 3-D one (x, y, theta: the robot translates
and rotates, Case 3), each with the /scenario text, C-obstacles computed here, the
activation of a breadth-first wave from the goal, its wavefronts, and a holonomic path
by steepest descent. A third file comes from the real `wenn simulate`.

For several robots: two small scenarios planned by the real `wenn plan` (two robots
coordinated in well under a second; two that cannot swap places in a corridor, whose
file has no /schedule), and a four-robot coordination file written with h5py.
"""
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True  # importing wennview must leave no __pycache__ behind

import h5py
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
from PIL import Image, ImageSequence  # noqa: E402

WENN = SOURCE = None
VIEWER = None

# The thesis section 5.1 workspace (28 x 28, three obstacles, a 1.96 x 0.96 robot,
# start (2.75, 4.25) and goal (23.75, 25.25)); the obstacle coordinates are made up,
# the thesis gives them only as a figure. Both header styles, comments, annotations.
SCENARIO_3D = """\
# Thesis section 5.1, Case 3: the robot translates and rotates freely.
Workspace:
0.0 28.0        # xmin xmax
0.0 28.0        # ymin ymax
Obstacles:
3 - Number of obstacles
Triangle - Type of obstacle
3 13 - Vertex 1
12 17 - Vertex 2
4 22 - Vertex 3
Rectangle
15 9
21 9
21 20
15 20
Polygon 5
7 2
10 3
11 8
8 10
6 6

Robots:
1 - Number of robots
Rectangle - Type of robot
.98 -.48
.98 .48
-.98 .48
-.98 -.48
Start:
2.75 4.25 20
Goal:
23.75 25.25 120
Settings:
resolution 0.5
orientations 18
"""

SCENARIO_2D = SCENARIO_3D.replace("Case 3: the robot translates and rotates freely",
                                  "Case 2: the robot translates at theta = 20 degrees") \
    .replace("Robots:", "Robot").replace("Workspace:", "Workspace") \
    .replace("23.75 25.25 120", "23.75 25.25 20").replace("orientations 18", "orientations 1")


# --- fixture generator ------------------------------------------------------------------

def _parse_fixture_polygons(text, section, count):
    lines = [l.split("#")[0].split(" - ")[0].strip() for l in text.splitlines()]
    lines = [l for l in lines if l]
    i = next(n for n, l in enumerate(lines) if l.rstrip(":").lower() == section) + 2
    polys = []
    for _ in range(count):
        n = {"triangle": 3, "rectangle": 4}.get(lines[i].lower()) or int(lines[i].split()[1])
        polys.append(np.array([[float(v) for v in l.split()] for l in lines[i + 1:i + 1 + n]]))
        i += 1 + n
    return polys


def _inside(px, py, poly):
    """Even-odd point in polygon, vectorised over px, py."""
    inside = np.zeros(px.shape, dtype=bool)
    n = len(poly)
    for a in range(n):
        (x1, y1), (x2, y2) = poly[a], poly[(a + 1) % n]
        cond = (y1 > py) != (y2 > py)
        with np.errstate(divide="ignore", invalid="ignore"):
            xint = x1 + (py - y1) * (x2 - x1) / (y2 - y1)
        inside ^= cond & (px < xint)
    return inside


def c_obstacles(obstacles, robot, res, size, thetas):
    """occupancy[x][y][t]: the robot (sampled densely) at cell centre x, y and
    orientation thetas[t] meets an obstacle or leaves the workspace."""
    n = int(round(size / res))
    centres = (np.arange(n) + 0.5) * res
    lo, hi = robot.min(axis=0), robot.max(axis=0)
    sx, sy = np.meshgrid(np.linspace(lo[0], hi[0], 9), np.linspace(lo[1], hi[1], 5))
    samples = np.column_stack([sx.ravel(), sy.ravel()])
    occ = np.zeros((n, n, len(thetas)), dtype=np.uint8)
    cx, cy = np.meshgrid(centres, centres, indexing="ij")
    for t, th in enumerate(thetas):
        c, s = math.cos(th), math.sin(th)
        rx = c * samples[:, 0] - s * samples[:, 1]
        ry = s * samples[:, 0] + c * samples[:, 1]
        px = cx[..., None] + rx
        py = cy[..., None] + ry
        hit = (px < 0) | (px > size) | (py < 0) | (py > size)
        for ob in obstacles:
            hit |= _inside(px, py, ob)
        occ[:, :, t] = hit.any(axis=-1)
    return occ


def slots(d):
    """The K = 1 neighbourhood in priority order (docs/RUN_FILE.md)."""
    offs = []
    for a in range(d):
        for sgn in (-1, 1):
            o = [0] * d
            o[a] = sgn
            offs.append(tuple(o))
    return sorted(offs)  # one non-zero entry each: lexicographic, -1 before +1


def shift(a, off, periodic, fill):
    """b[i] = a[i + off] (wrapping on periodic axes, fill elsewhere)."""
    b = a
    for axis, o in enumerate(off):
        if o == 0:
            continue
        if periodic[axis]:
            b = np.roll(b, -o, axis=axis)
        else:
            out = np.full_like(b, fill)
            src = [slice(None)] * b.ndim
            dst = [slice(None)] * b.ndim
            if o > 0:
                src[axis], dst[axis] = slice(o, None), slice(None, -o)
            else:
                src[axis], dst[axis] = slice(None, o), slice(-o, None)
            out[tuple(dst)] = b[tuple(src)]
            b = out
    return b


def bfs(occ, goal, periodic):
    """Distances (-1 unreached) and the wavefronts of the L1 wave from goal."""
    free = occ == 0
    dist = np.full(occ.shape, -1, dtype=np.int64)
    front = np.zeros(occ.shape, dtype=bool)
    front[goal] = True
    dist[goal] = 0
    waves = []
    k = 0
    offs = slots(occ.ndim)
    while front.any():
        waves.append(np.flatnonzero(front))
        grown = np.zeros_like(front)
        for off in offs:
            grown |= shift(front, off, periodic, False)
        front = grown & free & (dist < 0)
        k += 1
        dist[front] = k
    return dist, waves


def weights_of(dist, periodic):
    w = np.full(dist.shape, -1, dtype=np.int8)
    for s, off in enumerate(slots(dist.ndim)):
        nd = shift(dist, off, periodic, -1)
        take = (w < 0) & (dist > 0) & (nd == dist - 1)
        w[take] = s
    return w


def descend(weights, start, periodic):
    offs = slots(weights.ndim)
    p = tuple(start)
    path = [p]
    while weights[p] >= 0:
        o = offs[weights[p]]
        p = tuple((p[a] + o[a]) % weights.shape[a] if periodic[a] else p[a] + o[a]
                  for a in range(len(p)))
        path.append(p)
    return path


def make_planning_file(path, three_d, mode):
    text = SCENARIO_3D if three_d else SCENARIO_2D
    obstacles = _parse_fixture_polygons(text, "obstacles", 3)
    robot = _parse_fixture_polygons(text, "robots" if three_d else "robot", 1)[0]
    res, size = 0.5, 28.0
    nt = 18 if three_d else 1
    dtheta = 2 * math.pi / 18
    thetas = [k * dtheta for k in range(nt)] if three_d else [math.radians(20)]
    occ = c_obstacles(obstacles, robot, res, size, thetas)
    start = (5, 8, 1) if three_d else (5, 8)
    goal = (47, 50, 6) if three_d else (47, 50)
    if not three_d:
        occ = occ[:, :, 0]
    periodic = (0, 0, 1) if three_d else (0, 0)
    assert occ[start] == 0 and occ[goal] == 0, "fixture start/goal inside a C-obstacle"
    dist, waves = bfs(occ, goal, periodic)
    assert dist[start] > 0, "fixture goal does not reach the start"
    activation = np.where(dist >= 0, dist + 1, 0).astype(np.int32)
    weights = weights_of(dist, periodic)
    cells = descend(weights, start, periodic)
    hol = np.array([[0.25 + c[0] * res, 0.25 + c[1] * res,
                     c[2] * dtheta if three_d else math.radians(20)] for c in cells])
    neurons = np.concatenate(waves).astype(np.int64)
    offsets = np.concatenate([[0], np.cumsum([len(w) for w in waves])]).astype(np.int64)
    # Self-check against the format: activation rebuilt from the log alone.
    rebuilt = np.zeros(occ.size, dtype=np.int32)
    for k in range(len(waves)):
        rebuilt[neurons[offsets[k]:offsets[k + 1]]] = k + 1
    assert (rebuilt.reshape(occ.shape) == activation).all()

    with h5py.File(path, "w") as f:
        f.attrs["format_version"] = np.int64(1)
        f.attrs["format"] = "wenn run file"
        f.attrs["wenn_version"] = "0.1.0"
        f.attrs["command_line"] = "test_viewer.py fixture " + os.path.basename(path)
        f.create_dataset("scenario", data=text, dtype=h5py.string_dtype())
        g = f.create_group("fields/robot_1")
        d = occ.ndim
        g.attrs["dims"] = np.array(occ.shape, dtype=np.int64)
        g.attrs["periodic"] = np.array(periodic, dtype=np.uint8)
        g.attrs["axes"] = "x,y,theta" if three_d else "x,y"
        g.attrs["neighbourhood"] = "k<=1"
        g.attrs["neighbourhood_order"] = np.int64(1)
        g.attrs["mode"] = mode
        g.attrs["threads"] = np.int64(1)
        g.attrs["goal"] = np.array(goal, dtype=np.int64)
        g.attrs["start"] = np.array(start, dtype=np.int64)
        g.attrs["cycles"] = np.int64(len(waves))
        g.attrs["cell_size"] = np.array([res, res, dtheta][:d])
        g.attrs["first_centre"] = np.array([res / 2, res / 2, 0.0][:d])
        g["occupancy"] = occ.astype(np.uint8)
        g["activation"] = activation
        g["weights"] = weights
        g["wavefronts/neurons"] = neurons
        g["wavefronts/offsets"] = offsets
        f["paths/robot_1/holonomic"] = hol
        if three_d:
            # A stand-in for the car-like path: the holonomic one smoothed, sampled densely.
            k = np.linspace(0, len(hol) - 1, 3 * len(hol))
            xy = np.column_stack([np.interp(k, np.arange(len(hol)), hol[:, a]) for a in (0, 1)])
            kernel = np.ones(9) / 9
            xy = np.column_stack([np.convolve(np.pad(xy[:, a], 4, mode="edge"), kernel, "valid")
                                  for a in (0, 1)])
            heading = np.arctan2(np.gradient(xy[:, 1]), np.gradient(xy[:, 0]))
            f["paths/robot_1/carlike"] = np.column_stack([xy, heading])
    return path


# --- coordination fixtures --------------------------------------------------------------

# Two robots crossing in a small room (tests/tools/fixtures/two_robots.ws, which the
# replay page's tests plan too): `wenn plan` coordinates them in a 2-D coordination
# space in well under a second (76 samples a robot, in 33 x 33 cells). Robot 2 is a
# triangle, so that the two footprints differ.
def scenario_two():
    with open(os.path.join(SOURCE, "tests", "tools", "fixtures", "two_robots.ws")) as f:
        return f.read()

# Two robots swapping places in a corridor too narrow to pass: no schedule exists, and
# the run file has /fields/coordination but no /schedule.
SCENARIO_SWAP = """\
Workspace:
0.0 30.0
0.0 7.0
Obstacles:
0
Robot:
2
Rectangle
1 -1
1 1
-1 1
-1 -1
Rectangle
1 -1
1 1
-1 1
-1 -1
Start:
5.5 3.5 0
24.5 3.5 0
Goal:
24.5 3.5 0
5.5 3.5 0
Settings:
resolution 1
orientations 8
neighbourhood 2
protective_layer 1
coordination circles
"""


def make_four_robot_file(path):
    """A coordination run of four robots written with h5py as docs/RUN_FILE.md lays it
    out: a 4-D /fields/coordination (6 samples per robot, nothing in collision), each
    robot's coordination path, and a schedule in which the robots move one after the
    other (so each waits while the others move)."""
    k, n = 4, 6
    starts = [(4.0, 4.0), (16.0, 4.0), (16.0, 16.0), (4.0, 16.0)]
    text = ("Workspace:\n0 20\n0 20\nObstacles:\n0\nRobot:\n4\n" +
            "Rectangle\n1 -1\n1 1\n-1 1\n-1 -1\n" * k + "Start:\n" +
            "".join(f"{x:g} {y:g} 0\n" for x, y in starts) + "Goal:\n" +
            "".join(f"{x:g} {y + 2.5:g} 0\n" for x, y in starts))
    paths = [np.array([[x, y + 0.5 * i, 0.0] for i in range(n)]) for x, y in starts]
    samples = [[0] * k]
    for r in range(k):
        for _ in range(n - 1):
            samples.append(list(samples[-1]))
            samples[-1][r] += 1
    samples = np.array(samples, dtype=float)
    poses = np.stack([np.stack([paths[r][int(samples[t, r])] for r in range(k)])
                      for t in range(len(samples))])
    dims = (n,) * k
    dist = np.indices(dims).sum(axis=0)  # the L1 wave of k <= 1 from the last cell
    dist = (n - 1) * k - dist
    neurons = np.concatenate([np.flatnonzero(dist == d) for d in range(dist.max() + 1)])
    offsets = np.concatenate([[0], np.cumsum([(dist == d).sum()
                                              for d in range(dist.max() + 1)])])
    robots = ",".join(f"robot_{r + 1}" for r in range(k))
    with h5py.File(path, "w") as f:
        f.attrs["format_version"] = np.int64(1)
        f.attrs["format"] = "wenn run file"
        f.attrs["wenn_version"] = "0.1.0"
        f.attrs["command_line"] = "test_viewer.py fixture " + os.path.basename(path)
        f.create_dataset("scenario", data=text, dtype=h5py.string_dtype())
        g = f.create_group("fields/coordination")
        g.attrs["dims"] = np.array(dims, dtype=np.int64)
        g.attrs["periodic"] = np.zeros(k, dtype=np.uint8)
        g.attrs["axes"] = robots
        g.attrs["neighbourhood"] = "k<=1"
        g.attrs["neighbourhood_order"] = np.int64(1)
        g.attrs["mode"] = "event"
        g.attrs["goal"] = np.full(k, n - 1, dtype=np.int64)
        g.attrs["start"] = np.zeros(k, dtype=np.int64)
        g.attrs["cycles"] = np.int64(len(offsets) - 1)
        g.attrs["cell_size"] = np.ones(k)
        g.attrs["first_centre"] = np.zeros(k)
        g["occupancy"] = np.zeros(dims, dtype=np.uint8)
        g["activation"] = (dist + 1).astype(np.int32)
        g["wavefronts/neurons"] = neurons.astype(np.int64)
        g["wavefronts/offsets"] = offsets.astype(np.int64)
        for r in range(k):
            f[f"paths/robot_{r + 1}/coordination"] = paths[r]
        ds = f.create_dataset("schedule", data=poses)
        ds.attrs["robots"] = robots
        ds.attrs["motion"] = "each robot along its own path"
        ds.attrs["spacing"] = 0.5
        f["schedule_samples"] = samples
    return path, len(samples)


# --- checks -----------------------------------------------------------------------------

def run_viewer(*args, timeout=120):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, VIEWER, *args], capture_output=True, text=True,
                          timeout=timeout, env=env)


class ViewerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="wenn_viewer_")
        os.environ["MPLCONFIGDIR"] = os.path.join(cls.tmp, "mpl")
        cls.sim = cls.simulate("sim.h5")
        cls.sim_event = cls.simulate("sim_event.h5", "--mode", "event")
        cls.plan2 = make_planning_file(os.path.join(cls.tmp, "plan2d.h5"), False, "sweep")
        cls.plan3 = make_planning_file(os.path.join(cls.tmp, "plan3d.h5"), True, "event")
        cls.coord2 = cls.plan_scenario("coord2", scenario_two(), 0)
        cls.swap = cls.plan_scenario("swap", SCENARIO_SWAP, 3)
        cls.coord4, cls.coord4_steps = make_four_robot_file(os.path.join(cls.tmp, "coord4.h5"))

    @classmethod
    def plan_scenario(cls, name, text, status):
        scenario = os.path.join(cls.tmp, f"{name}.ws")
        with open(scenario, "w") as f:
            f.write(text)
        out = os.path.join(cls.tmp, f"{name}.h5")
        p = subprocess.run([WENN, "plan", scenario, "--out", out, "--mode", "event"],
                           capture_output=True, text=True, timeout=120)
        if p.returncode != status:
            raise RuntimeError(f"wenn plan {name}: exit {p.returncode}, expected {status}: "
                               f"{p.stdout}{p.stderr}")
        return out

    @classmethod
    def simulate(cls, name, *extra):
        out = os.path.join(cls.tmp, name)
        p = subprocess.run([WENN, "simulate", "--map",
                            os.path.join(SOURCE, "scenarios/maps/default.map"),
                            "--goal", "8", "8", *extra, "--out", out],
                           capture_output=True, text=True, timeout=120)
        if p.returncode != 0:
            raise RuntimeError(f"wenn simulate failed ({p.returncode}): {p.stderr}")
        return out

    @classmethod
    def tearDownClass(cls):
        if os.environ.get("WENN_KEEP_TEST_FILES"):
            print(f"\nviewer test files kept in {cls.tmp}", file=sys.stderr)
        else:
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def assert_png_not_blank(self, path):
        self.assertTrue(os.path.isfile(path), f"{path} not written")
        img = mpimg.imread(path)
        self.assertGreaterEqual(img.ndim, 3, path)
        rgb = img[..., :3]
        self.assertGreater(float(rgb.std()), 0.05, f"{path} looks blank")
        colours = np.unique((rgb.reshape(-1, 3) * 255).round().astype(np.uint8), axis=0)
        self.assertGreater(len(colours), 2, f"{path} has {len(colours)} colours")
        self.assertGreater(img.shape[0], 200, path)
        self.assertGreater(img.shape[1], 200, path)

    def assert_ok(self, p):
        self.assertEqual(p.returncode, 0, f"stdout:\n{p.stdout}\nstderr:\n{p.stderr}")

    def figures(self, run, name, expected, absent=()):
        out = os.path.join(self.tmp, name)
        p = run_viewer("figures", run, "--out", out)
        self.assert_ok(p)
        for fig in expected:
            self.assert_png_not_blank(os.path.join(out, fig))
        for fig in absent:
            self.assertFalse(os.path.exists(os.path.join(out, fig)), fig)
        return p

    # --- figures ---------------------------------------------------------------------

    def test_figures_3d_planning(self):
        self.figures(self.plan3, "fig3d", ["workspace.png", "cspace.png", "cspace_stack.png",
                                           "field.png", "path.png"])

    def test_figures_2d_planning(self):
        self.figures(self.plan2, "fig2d", ["workspace.png", "cspace.png", "field.png",
                                           "path.png"], absent=["cspace_stack.png"])

    def test_figures_simulate(self):
        p = self.figures(self.sim, "figsim", ["cspace.png", "field.png"],
                         absent=["workspace.png", "path.png", "cspace_stack.png"])
        self.assertIn("workspace.png skipped", p.stdout)
        self.assertIn("path.png skipped", p.stdout)

    def test_figures_field_and_robot_options(self):
        out = os.path.join(self.tmp, "figopt")
        p = run_viewer("figures", self.plan2, "--out", out, "--field", "robot_1",
                          "--robot", "robot_1")
        self.assert_ok(p)
        self.assert_png_not_blank(os.path.join(out, "path.png"))

    def test_figures_of_thesis_cases_1_to_3(self):
        """Every figure of cases 1-3, from fresh `wenn plan --figures` runs."""
        for case in (1, 2, 3):
            with self.subTest(case=case):
                scenario = os.path.join(SOURCE, "scenarios", f"case{case}.ws")
                run = os.path.join(self.tmp, f"case{case}.h5")
                out = os.path.join(self.tmp, f"figcase{case}")
                p = subprocess.run([WENN, "plan", scenario, "--out", run, "--figures", out],
                                   capture_output=True, text=True, timeout=300)
                self.assertEqual(p.returncode, 0, p.stderr)
                with h5py.File(run, "r") as f:
                    self.assertIn("paths/robot_1/holonomic", f)
                want = ["workspace.png", "cspace.png", "field.png", "path.png"]
                if case == 3:
                    want.append("cspace_stack.png")
                for name in want:
                    self.assert_png_not_blank(os.path.join(out, name))

    def plan_car(self, name, scenario_path):
        run = os.path.join(self.tmp, f"{name}.h5")
        out = os.path.join(self.tmp, f"fig{name}")
        p = subprocess.run([WENN, "plan", scenario_path, "--out", run, "--figures", out],
                           capture_output=True, text=True, timeout=300)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        return run, out, p

    def test_figures_of_case_4_the_car(self):
        """Figure 5.7 from the run file: carlike.png, its reversals those of the file."""
        run, out, p = self.plan_car("case4", os.path.join(SOURCE, "scenarios", "case4.ws"))
        for name in ("workspace.png", "cspace_stack.png", "path.png", "carlike.png"):
            self.assert_png_not_blank(os.path.join(out, name))
        with h5py.File(run, "r") as f:
            car = f["paths/robot_1/carlike"]
            self.assertEqual(car.shape[1], 4)
            words = car.attrs["words"]
            words = words.decode() if isinstance(words, bytes) else str(words)
            self.assertEqual(len(words.split(" | ")), int(car.attrs["pieces"]))
            d = car[:, 3]
        self.assertTrue(set(np.unique(d)) <= {-1.0, 1.0})
        cusps = int((d[1:] != d[:-1]).sum())
        self.assertIn(f"carlike.png ({cusps} reversal", p.stdout)
        gif = os.path.join(self.tmp, "case4.gif")
        a = run_viewer("animate", run, "--out", gif, "--max-frames", "8")
        self.assert_ok(a)
        self.assert_gif(gif)

    def test_figures_mark_the_reversals(self):
        """A sideways shift in an open room needs reversals; the figure marks each one."""
        scenario = os.path.join(self.tmp, "shift.ws")
        with open(scenario, "w") as f:
            f.write("Workspace:\n0 10\n0 10\nObstacles:\n0\nRobot:\n1\nRectangle\n"
                    ".6 -.3\n.6 .3\n-.3 .3\n-.3 -.3\nStart:\n5 5 0\nGoal:\n5 6.5 0\n"
                    "Settings:\nresolution 0.5\norientations 18\nkinematics carlike\n")
        run, out, p = self.plan_car("shift", scenario)
        with h5py.File(run, "r") as f:
            d = f["paths/robot_1/carlike"][:, 3]
        cusps = int((d[1:] != d[:-1]).sum())
        self.assertGreaterEqual(cusps, 1)
        self.assertIn(f"carlike.png ({cusps} reversal", p.stdout)
        self.assert_png_not_blank(os.path.join(out, "carlike.png"))

    # --- animation -------------------------------------------------------------------

    def assert_gif(self, path, min_frames=2):
        self.assertTrue(os.path.isfile(path))
        with Image.open(path) as im:
            self.assertGreaterEqual(im.n_frames, min_frames)
            im.seek(im.n_frames // 2)
            a = np.asarray(im.convert("RGB"), dtype=float) / 255
            self.assertGreater(a.std(), 0.05)
            return im.n_frames

    def test_animate_simulate(self):
        out = os.path.join(self.tmp, "sim.gif")
        p = run_viewer("animate", self.sim, "--out", out, "--max-frames", "24")
        self.assert_ok(p)
        n = self.assert_gif(out)
        self.assertLessEqual(n, 24)

    def test_animate_3d_with_path(self):
        out = os.path.join(self.tmp, "plan3d.gif")
        p = run_viewer("animate", self.plan3, "--out", out, "--max-frames", "12")
        self.assert_ok(p)
        self.assertLessEqual(self.assert_gif(out), 12)

    def test_animate_every(self):
        out = os.path.join(self.tmp, "plan2d.gif")
        with h5py.File(self.plan2, "r") as f:
            cycles = int(f["fields/robot_1"].attrs["cycles"])
        p = run_viewer("animate", self.plan2, "--out", out, "--every", "10")
        self.assert_ok(p)
        # frames at 0, 10, 20, ... and the last cycle
        self.assertEqual(self.assert_gif(out), len(range(0, cycles, 10)) +
                         (0 if (cycles - 1) % 10 == 0 else 1))

    def test_animate_frames_at_picture_size_match_replay(self):
        """A 1024 x 512 map in a 512-pixel panel: one frame pixel per 2 x 2 neurons. Each
        frame against `wenn replay --cycle K --export` at that scale: white where a block
        holds a neuron of the frame's wavefront, coloured where it holds an active one,
        black where most of it is obstacle, grey elsewhere."""
        rng = np.random.default_rng(7)
        img = np.where(rng.random((512, 1024)) < 0.25, 0, 255).astype(np.uint8)
        img[250:262, 500:524] = 255
        pgm = os.path.join(self.tmp, "wide.pgm")
        with open(pgm, "wb") as f:
            f.write(b"P5\n1024 512\n255\n" + img.tobytes())
        run = os.path.join(self.tmp, "wide.h5")
        subprocess.run([WENN, "simulate", "--map", pgm, "--goal", "512", "256", "--mode",
                        "event", "--out", run], check=True, capture_output=True, timeout=120)
        with h5py.File(run, "r") as f:
            cycles = int(f["fields/map"].attrs["cycles"])
            occ = f["fields/map/occupancy"][...] > 0
        gif = os.path.join(self.tmp, "wide.gif")
        every = 97
        self.assert_ok(run_viewer("animate", run, "--out", gif, "--every", str(every)))
        with Image.open(gif) as im:
            frames = [np.asarray(fr.convert("RGB")).astype(int)
                      for fr in ImageSequence.Iterator(im)]
        shown = list(range(0, cycles, every)) + ([cycles - 1] if (cycles - 1) % every else [])
        self.assertEqual(len(frames), len(shown))

        def blocks(mask):  # [x][y] neurons -> [row][column] of 2 x 2 blocks
            return mask.reshape(512, 2, 256, 2).any(axis=(1, 3)).T

        majority = (occ.reshape(512, 2, 256, 2).sum(axis=(1, 3)) > 2).T
        for i in (1, len(shown) // 2, len(shown) - 1):
            K = shown[i] + 1  # the frame of wavefront c shows the state after it

            def active_at(k):
                out = os.path.join(self.tmp, f"wide-{k}.h5")
                subprocess.run([WENN, "replay", run, "--cycle", str(k), "--export", out],
                               check=True, capture_output=True, timeout=120)
                with h5py.File(out, "r") as f:
                    return f["fields/map/activation"][...] > 0

            now, before = active_at(K), active_at(K - 1)
            want = np.full((256, 512), "r")
            want[majority] = "o"
            want[blocks(now)] = "a"
            want[blocks(now & ~before)] = "f"
            # The panel: 60 pixels in from the left and the top (0.75 in at 80 dpi), y
            # from the top as in the image; its outermost pixels carry the axes' frame.
            panel = frames[i][60:60 + 256, 60:60 + 512]
            got = np.full((256, 512), "a")
            got[(panel > 240).all(axis=-1)] = "f"
            got[(panel < 20).all(axis=-1)] = "o"
            got[(np.abs(panel - 158) < 6).all(axis=-1)] = "r"
            inner = np.zeros((256, 512), bool)
            inner[2:-2, 2:-2] = True
            inner[128 - 12:128 + 12, 256 - 12:256 + 12] = False  # the goal's star
            bad = np.argwhere(inner & (got != want))
            self.assertEqual(len(bad), 0, f"frame {i} (cycle {K}): {len(bad)} pixels differ, "
                             f"first at row, column {bad[:3].tolist()}: got "
                             f"{[got[tuple(b)] for b in bad[:3]]}, want "
                             f"{[want[tuple(b)] for b in bad[:3]]}")

    # --- dynamics --------------------------------------------------------------------

    def test_dynamics_two_files(self):
        out = os.path.join(self.tmp, "dyn.png")
        p = run_viewer("dynamics", self.sim, self.sim_event, "--out", out,
                          "--labels", "sweep,event")
        self.assert_ok(p)
        self.assert_png_not_blank(out)

    def test_dynamics_default_labels(self):
        out = os.path.join(self.tmp, "dyn2.png")
        p = run_viewer("dynamics", self.plan2, self.plan3, "--out", out)
        self.assert_ok(p)
        self.assert_png_not_blank(out)

    def test_dynamics_label_count_mismatch(self):
        p = run_viewer("dynamics", self.sim, self.plan2, "--out",
                          os.path.join(self.tmp, "x.png"), "--labels", "only-one")
        self.assert_one_line_error(p, "--labels")

    # --- bad input -------------------------------------------------------------------

    def assert_one_line_error(self, p, name):
        self.assertEqual(p.returncode, 2, p.stderr)
        lines = p.stderr.splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertTrue(lines[0].startswith(f"wenn_view: {name}: "), lines[0])

    def test_bad_inputs(self):
        missing = os.path.join(self.tmp, "missing.h5")
        text = os.path.join(self.tmp, "notes.txt")
        with open(text, "w") as f:
            f.write("not hdf5\n")
        foreign = os.path.join(self.tmp, "foreign.h5")
        with h5py.File(foreign, "w") as f:
            f["x"] = np.arange(3)
        future = os.path.join(self.tmp, "future.h5")
        shutil.copy(self.sim, future)
        with h5py.File(future, "a") as f:
            f.attrs["format_version"] = np.int64(99)
        for bad in (missing, text, foreign, future, self.tmp):
            for cmd in (["figures", bad, "--out", os.path.join(self.tmp, "bad")],
                        ["animate", bad, "--out", os.path.join(self.tmp, "bad.gif")],
                        ["dynamics", self.sim, bad, "--out", os.path.join(self.tmp, "b.png")]):
                with self.subTest(file=os.path.basename(bad), cmd=cmd[0]):
                    p = run_viewer(*cmd)
                    self.assert_one_line_error(p, bad)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "bad.gif")))

    def test_no_command_writes_over_its_run_file(self):
        # The output named as the input (or a link to it), or a figures folder holding
        # the input under a figure's name: one line, exit 2, the input as it was.
        folder = os.path.join(self.tmp, "over")
        os.makedirs(folder, exist_ok=True)
        run = os.path.join(folder, "path.png")  # a run file under a figure's name
        shutil.copy(self.sim, run)
        link = os.path.join(folder, "link.gif")
        os.symlink(run, link)
        with open(run, "rb") as f:
            before = f.read()
        for cmd in (["figures", run, "--out", folder],
                    ["figures", run, "--out", run],
                    ["animate", run, "--out", run],
                    ["animate", run, "--out", link],
                    ["dynamics", self.sim, run, "--out", link]):
            with self.subTest(cmd=cmd):
                p = run_viewer(*cmd)
                self.assert_one_line_error(p, cmd[-1])
                self.assertIn("the input is left as it was", p.stderr)
                with open(run, "rb") as f:
                    self.assertEqual(f.read(), before)
                self.assertEqual(sorted(os.listdir(folder)), ["link.gif", "path.png"])

    def test_unknown_field(self):
        p = run_viewer("figures", self.sim, "--out", os.path.join(self.tmp, "nf"),
                          "--field", "nope")
        self.assert_one_line_error(p, self.sim)
        self.assertIn("nope", p.stderr)

    # --- several coordinated robots ------------------------------------------------

    COORDINATION_PNGS = ["coordination_start.png", "coordination_paths.png",
                         "coordination_time.png"]

    @staticmethod
    def robot_colours():
        sys.path.insert(0, os.path.join(SOURCE, "tools", "viewer"))
        from wennview import coordination
        from matplotlib.colors import to_rgb
        return [np.array(to_rgb(coordination.robot_colour(r))) for r in range(8)]

    def test_figures_of_two_coordinated_robots(self):
        with h5py.File(self.coord2, "r") as f:
            steps = f["schedule"].shape[0]
            # The default axes: one cell per row of each robot's coordination_cells,
            # consecutive runs of its samples from the first to the last, some of them
            # stretches of several samples (the fixture's robots meet only near the
            # middle).
            cells = [f[f"paths/robot_{r}/coordination_cells"][...] for r in (1, 2)]
            self.assertEqual(f["fields/coordination"].attrs["dims"].tolist(),
                             [len(c) for c in cells])
            for r, c in enumerate(cells, 1):
                n = len(f[f"paths/robot_{r}/coordination"])
                self.assertEqual(c[0, 0], 0)
                self.assertEqual(c[-1, 1], n - 1)
                self.assertTrue(np.all(c[1:, 0] == c[:-1, 1] + 1))
                self.assertLess(len(c), n)
        self.assertLessEqual(steps, 200)
        p = self.figures(self.coord2, "figcoord2", ["workspace.png", "path.png"] +
                         self.COORDINATION_PNGS + ["coordination_diagram.png"],
                         absent=["coordination_pairs.png"])
        out = os.path.join(self.tmp, "figcoord2")
        gif = os.path.join(out, "coordination.gif")
        self.assertEqual(self.assert_gif(gif), steps)  # one frame per step
        self.assertLess(os.path.getsize(gif), 3_000_000)
        self.assertIn(f"coordination.gif: {steps} frames", p.stdout)

        # coordination_start.png: each robot's colour fills its start, and only its own;
        # the goals are outlines only. The workspace is the only area of its fill
        # colour, which gives the world-to-pixel map.
        img = mpimg.imread(os.path.join(out, "coordination_start.png"))[..., :3]
        ws = np.all(np.abs(img - np.array([251, 251, 247]) / 255) < 1.5 / 255, axis=-1)
        rows, cols = np.nonzero(ws)
        top, bottom, left, right = rows.min(), rows.max(), cols.min(), cols.max()

        def pixel(x, y):  # the workspace is [0, 24] x [0, 24]
            return (int(round(bottom - y / 24 * (bottom - top))),
                    int(round(left + x / 24 * (right - left))))

        def share(colour, x, y):
            r, c = pixel(x, y)
            win = img[r - 5:r + 6, c - 5:c + 6]
            return float(np.all(np.abs(win - colour) < 10 / 255, axis=-1).mean())

        colours = self.robot_colours()
        starts = [(4.5, 12.5), (12.5, 19.5)]
        goals = [(19.5, 12.5), (12.5, 4.5)]
        for r in range(2):
            with self.subTest(robot=r + 1):
                self.assertGreater(share(colours[r], *starts[r]), 0.5)
                self.assertEqual(share(colours[1 - r], *starts[r]), 0.0)
                self.assertLess(share(colours[r], *goals[r]), 0.05)

    def test_motion_gif(self):
        with h5py.File(self.coord2, "r") as f:
            steps = f["schedule"].shape[0]
        out = os.path.join(self.tmp, "motion_every.gif")
        p = run_viewer("motion", self.coord2, "--out", out, "--every", "10")
        self.assert_ok(p)
        # frames at steps 0, 10, 20, ... and the last step
        self.assertEqual(self.assert_gif(out), len(range(0, steps, 10)) +
                         (0 if (steps - 1) % 10 == 0 else 1))
        out = os.path.join(self.tmp, "motion_max.gif")
        p = run_viewer("motion", self.coord2, "--out", out, "--max-frames", "7")
        self.assert_ok(p)
        self.assertEqual(self.assert_gif(out), 7)
        with Image.open(out) as im:
            first = np.asarray(im.convert("RGB"), dtype=float)
            im.seek(im.n_frames - 1)
            last = np.asarray(im.convert("RGB"), dtype=float)
        self.assertGreater(np.abs(first - last).max(axis=-1).astype(bool).mean(), 0.002,
                           "the robots do not move between the first and last frames")

    def test_coordination_failure_file(self):
        """No schedule (the robots block each other): no coordination figures, no crash."""
        with h5py.File(self.swap, "r") as f:
            self.assertIn("fields/coordination", f)
            self.assertNotIn("schedule", f)
        p = self.figures(self.swap, "figswap", ["workspace.png", "cspace.png"],
                         absent=self.COORDINATION_PNGS + ["coordination_diagram.png",
                                                          "coordination_pairs.png",
                                                          "coordination.gif"])
        self.assertIn("no /schedule", p.stdout)
        p = run_viewer("motion", self.swap, "--out", os.path.join(self.tmp, "swap.gif"))
        self.assert_one_line_error(p, self.swap)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "swap.gif")))

    def test_coordination_field_selected(self):
        """A coordination field is not drawn as a workspace: a 4-D one (the only field of
        its file) gets the coordination figures, one panel per pair of robots instead of
        the 2-robot diagram, and a one-line refusal to animate; the 2-D one animates."""
        out = os.path.join(self.tmp, "figcoord4")
        p = run_viewer("figures", self.coord4, "--out", out)
        self.assert_ok(p)
        for name in self.COORDINATION_PNGS + ["coordination_pairs.png"]:
            self.assert_png_not_blank(os.path.join(out, name))
        for name in ("cspace.png", "field.png", "cspace_stack.png",
                     "coordination_diagram.png"):
            self.assertFalse(os.path.exists(os.path.join(out, name)), name)
        self.assertIn("coordination space", p.stdout)
        self.assertEqual(self.assert_gif(os.path.join(out, "coordination.gif")),
                         self.coord4_steps)
        self.assertIn("every 1 step of", p.stdout)
        p = run_viewer("animate", self.coord4, "--out", os.path.join(self.tmp, "c4.gif"))
        self.assert_one_line_error(p, self.coord4)
        self.assertIn("4 axes", p.stderr)
        gif = os.path.join(self.tmp, "coord2_field.gif")
        p = run_viewer("animate", self.coord2, "--field", "coordination", "--out", gif,
                       "--max-frames", "5")
        self.assert_ok(p)
        self.assertLessEqual(self.assert_gif(gif), 5)

    def test_schedule_reader(self):
        sys.path.insert(0, os.path.join(SOURCE, "tools", "viewer"))
        from wennview import runfile
        run = runfile.read(self.coord4)
        s = run.schedule
        self.assertEqual(s.robots, ["robot_1", "robot_2", "robot_3", "robot_4"])
        self.assertEqual(s.poses.shape, (self.coord4_steps, 4, 3))
        # robot r moves in steps 5r+1 .. 5r+5 and waits the 5r steps before
        self.assertEqual([s.arrival(r) for r in range(4)], [5, 10, 15, 20])
        self.assertEqual([s.waits(r) for r in range(4)], [0, 5, 10, 15])
        self.assertTrue(run.fields["coordination"].is_coordination)
        bad = os.path.join(self.tmp, "bad_schedule.h5")
        shutil.copy(self.coord4, bad)
        with h5py.File(bad, "a") as f:
            del f["schedule"]
            f["schedule"] = np.zeros((3, 4, 2))
        p = run_viewer("motion", bad, "--out", os.path.join(self.tmp, "bad_schedule.gif"))
        self.assert_one_line_error(p, bad)
        self.assertIn("/schedule", p.stderr)

    # --- scenario parser -------------------------------------------------------------

    def test_scenario_parser(self):
        sys.path.insert(0, os.path.join(SOURCE, "tools", "viewer"))
        from wennview import scenario
        for text in (SCENARIO_3D, SCENARIO_2D):
            sc = scenario.parse(text)
            self.assertEqual(sc.workspace, (0.0, 28.0, 0.0, 28.0))
            self.assertEqual([len(o.vertices) for o in sc.obstacles], [3, 4, 5])
            self.assertEqual(sc.obstacles[0].vertices[0], (3.0, 13.0))
            self.assertEqual(len(sc.robots), 1)
            self.assertEqual(sc.robots[0].vertices[0], (0.98, -0.48))
            self.assertEqual(sc.starts, [(2.75, 4.25, 20.0)])
            self.assertEqual(sc.settings["resolution"], "0.5")
        two = scenario.parse("Workspace\n0 10\n0 5\nObstacles:\n1\nPolygon\n4\n1 1\n2 1\n2 2\n"
                             "1 2\nRobots:\n2\nTriangle\n0 0\n1 0\n0 1\nSquare\n0 0\n1 0\n1 1\n"
                             "0 1\nStart:\n1 1 0\n3 3 90\nGoal:\n8 4 0\n9 1 45\n")
        self.assertEqual(len(two.robots), 2)
        self.assertEqual(two.goals[1], (9.0, 1.0, 45.0))
        self.assertEqual(len(two.obstacles[0].vertices), 4)
        with self.assertRaises(scenario.ScenarioError):
            scenario.parse("Obstacles:\n2\nTriangle\n0 0\n1 0\n0 1\n")

    def test_problem_group_matches_the_scenario_text(self):
        # `wenn plan` stores the problem as numbers (/problem); read back, it must say
        # what the verbatim /scenario says, as the viewer's own parser reads that text.
        sys.path.insert(0, os.path.join(SOURCE, "tools", "viewer"))
        from wennview import runfile, scenario
        for path in (self.coord2, self.swap):
            run = runfile.read(path, False)
            self.assertIsNotNone(run.problem, path)
            numbers = scenario.from_problem(run.problem)
            text = scenario.parse(run.scenario_text)
            self.assertEqual(numbers.workspace, text.workspace)
            self.assertEqual([o.vertices for o in numbers.obstacles],
                             [o.vertices for o in text.obstacles])
            self.assertEqual([o.kind.lower() for o in numbers.obstacles],
                             [o.kind.lower() for o in text.obstacles])
            self.assertEqual([r.vertices for r in numbers.robots],
                             [r.vertices for r in text.robots])
            for got, want in zip(numbers.starts + numbers.goals, text.starts + text.goals):
                self.assertEqual(got[:2], want[:2])
                self.assertAlmostEqual(got[2], want[2], places=9)
            self.assertEqual(len(numbers.starts), len(text.starts))
            for key, value in text.settings.items():
                self.assertIn(key, numbers.settings)
                try:
                    self.assertEqual(float(numbers.settings[key]), float(value), key)
                except ValueError:
                    self.assertEqual(numbers.settings[key], value, key)


def main():
    global WENN, SOURCE, VIEWER
    if len(sys.argv) < 3:
        sys.exit("usage: test_viewer.py WENN_BINARY SOURCE_DIR [--shard I/N | unittest options]")
    WENN, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    VIEWER = os.path.join(SOURCE, "tools", "viewer", "wenn_view.py")
    rest = sys.argv[3:]
    if rest[:1] == ["--shard"] and len(rest) == 2:
        # Every N-th test from the I-th, in name order: ctest runs the N shards side by
        # side, and a new test lands in some shard without anyone listing it.
        i, n = (int(v) for v in rest[1].split("/"))
        names = sorted(unittest.TestLoader().getTestCaseNames(ViewerTest))
        suite = unittest.TestSuite(ViewerTest(t) for t in names[i::n])
        result = unittest.TextTestRunner(verbosity=2).run(suite)
        sys.exit(0 if result.wasSuccessful() and result.testsRun > 0 else 1)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)


if __name__ == "__main__":
    main()
