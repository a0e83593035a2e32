#!/usr/bin/python3
"""Tests of tools/viewer/wenn_view.py, the run-file viewer.

Usage: /usr/bin/python3 test_viewer.py WENN_BINARY SOURCE_DIR [unittest options]

Two planning-like run files are made here with h5py exactly as docs/RUN_FILE.md lays
them out (`wenn plan` does not exist yet): a 2-D one (a rectangular robot translating
at a fixed orientation, thesis Case 2) and a 3-D one (x, y, theta: the robot translates
and rotates, Case 3), each with the /scenario text, C-obstacles computed here, the
activation of a breadth-first wave from the goal, its wavefronts, and a holonomic path
by steepest descent. A third file comes from the real `wenn simulate`.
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
from PIL import Image  # noqa: E402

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

    def test_unknown_field(self):
        p = run_viewer("figures", self.sim, "--out", os.path.join(self.tmp, "nf"),
                          "--field", "nope")
        self.assert_one_line_error(p, self.sim)
        self.assertIn("nope", p.stderr)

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


def main():
    global WENN, SOURCE, VIEWER
    if len(sys.argv) < 3:
        sys.exit("usage: test_viewer.py WENN_BINARY SOURCE_DIR [unittest options]")
    WENN, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    VIEWER = os.path.join(SOURCE, "tools", "viewer", "wenn_view.py")
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)


if __name__ == "__main__":
    main()
