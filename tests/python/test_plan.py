"""wenn.plan against `wenn plan`: the same run file, paths as arrays, the same errors."""

import os

import h5py
import numpy as np
import pytest
import wenn

from conftest import SOURCE_DIR, cli, memory_message_at_the_command_line
from test_simulate import assert_same_files

CASE1 = os.path.join(SOURCE_DIR, "scenarios", "case1.ws")


def test_plan_equals_the_command_line(tmp_path):
    code, _, err = cli("plan", CASE1, "--mode", "event", "--threads", 2, "--out", tmp_path / "cli.h5")
    assert code == 0, err
    p = wenn.plan(CASE1, mode="event", threads=2, out=tmp_path / "py.h5")
    assert_same_files(tmp_path / "cli.h5", tmp_path / "py.h5")
    (robot,) = p.robots
    assert robot.name == "robot_1" and robot.why is None
    with h5py.File(tmp_path / "cli.h5", "r") as f:
        np.testing.assert_array_equal(robot.path, f["paths/robot_1/holonomic"][()])
        np.testing.assert_array_equal(robot.field.activation, f["fields/robot_1/activation"][()])
        assert robot.goal == tuple(f["fields/robot_1"].attrs["goal"])
    # The path descends the field: one activation less a step, to the goal's 1.
    field = robot.field
    cells = [tuple(np.round((r[:2] - field.attributes["first_centre"]) / field.attributes["cell_size"]).astype(int))
             for r in robot.path]
    acts = [field.activation[c] for c in cells]
    assert acts == list(range(acts[0], 0, -1))
    assert robot.carlike is None and robot.carlike_why is None


def test_plan_from_text_without_a_file(tmp_path):
    with open(CASE1) as f:
        text = f.read()
    p = wenn.plan(text)
    q = wenn.plan(CASE1)
    assert p.scenario == text
    np.testing.assert_array_equal(p.robots[0].path, q.robots[0].path)
    assert os.listdir(tmp_path) == []


def test_no_path_is_said_not_raised(tmp_path):
    with open(CASE1) as f:
        text = f.read()
    # The start inside obstacle 3: a reason, as the command line prints it, no exception.
    text = text.replace("Start:\n2.75 4.25 0", "Start:\n8.25 6.0 0")
    p = wenn.plan(text, out=tmp_path / "py.h5")
    (robot,) = p.robots
    assert robot.path is None and robot.why.startswith("the start is in collision")
    assert robot.field.status == "equilibrium"
    with open(tmp_path / "s.ws", "w") as f:
        f.write(text)
    code, out, _ = cli("plan", tmp_path / "s.ws", "--out", tmp_path / "cli.h5")
    assert code == 3 and f"path   none: {robot.why}" in out


def test_bad_scenarios_raise_the_command_lines_message(tmp_path):
    bad = os.path.join(SOURCE_DIR, "tests", "bad_inputs")
    for name in ("truncated.ws", "nan_vertex.ws", "no_goal.ws", "turning_radius_tiny.ws"):
        path = os.path.join(bad, name)
        with pytest.raises(ValueError) as e:
            wenn.plan(path, out=tmp_path / "o.h5")
        code, _, err = cli("plan", path, "--out", tmp_path / "o.h5")
        assert code == 2 and err == f"wenn: {e.value}\n"
        # As text, the message names "scenario" in place of the file.
        with open(path, "rb") as f:
            text = f.read().decode("latin-1")
        if "\n" in text:
            with pytest.raises(ValueError) as t:
                wenn.plan(text)
            assert str(t.value) == "scenario" + str(e.value)[len(path):]
    assert os.listdir(tmp_path) == []


def test_a_spacing_too_fine_for_memory_is_refused_before_allocating(tmp_path):
    path = os.path.join(SOURCE_DIR, "tests", "bad_inputs", "coordination_spacing_tiny.ws")
    with pytest.raises(ValueError, match="a larger coordination_spacing gives fewer samples"):
        wenn.plan(path, out=tmp_path / "o.h5")
    assert os.listdir(tmp_path) == []


def test_out_is_never_the_scenario_it_reads(tmp_path):
    scenario = tmp_path / "s.ws"
    with open(CASE1, "rb") as f:
        text = f.read()
    scenario.write_bytes(text)
    os.link(scenario, tmp_path / "hard.h5")
    for out in (scenario, tmp_path / "hard.h5"):
        with pytest.raises(ValueError, match="expected out to name a file other than the "
                                             "scenario it reads"):
            wenn.plan(scenario, out=out)
        assert scenario.read_bytes() == text
    assert sorted(os.listdir(tmp_path)) == ["hard.h5", "s.ws"]


# Two unit squares crossing at right angles through the middle of an open room (the
# command line's coordination test has the same), and the two swapping places in a
# corridor, which no schedule can do.
TWO_SQUARES = ("Robots:\n2\n"
               "Rectangle\n.5 -.5\n.5 .5\n-.5 .5\n-.5 -.5\n"
               "Rectangle\n.5 -.5\n.5 .5\n-.5 .5\n-.5 -.5\n")
CROSSING = ("Workspace:\n0 12\n0 12\nObstacles:\n0\n" + TWO_SQUARES +
            "Start:\n2 6 0\n6 2 0\nGoal:\n10 6 0\n6 10 0\n"
            "Settings:\nresolution 0.5\nprotective_layer 0\ncoordination polygons\n")
SWAP = ("Workspace:\n0 20\n0 1.6\nObstacles:\n0\n" + TWO_SQUARES +
        "Start:\n2 0.8 0\n18 0.8 0\nGoal:\n18 0.8 0\n2 0.8 0\n"
        "Settings:\nresolution 0.2\nprotective_layer 0\n")


def check_schedule(c):
    """The schedule against its own parts: every pose is its robot's path sample at that
    step, and every robot goes from its first sample to its last, at most one a step."""
    T, R, _ = c.schedule.shape
    assert c.samples.shape == (T, R) and c.makespan == T - 1 and len(c.paths) == R
    for r in range(R):
        s = c.samples[:, r]
        assert s[0] == 0 and s[-1] == len(c.paths[r]) - 1
        assert set(np.diff(s)) <= {0, 1}
        np.testing.assert_array_equal(c.schedule[:, r], c.paths[r][s])


def test_several_robots_are_coordinated_as_the_command_line(tmp_path):
    with open(tmp_path / "crossing.ws", "w") as f:
        f.write(CROSSING)
    code, out, err = cli("plan", tmp_path / "crossing.ws", "--mode", "event", "--out",
                         tmp_path / "cli.h5")
    assert code == 0, err
    p = wenn.plan(tmp_path / "crossing.ws", mode="event", out=tmp_path / "py.h5")
    assert_same_files(tmp_path / "cli.h5", tmp_path / "py.h5")
    c = p.coordination
    assert c.outcome == "found" and c.why is None and c.robots == ()
    for name in ("cli.h5", "py.h5"):
        with h5py.File(tmp_path / name, "r") as f:
            np.testing.assert_array_equal(c.schedule, f["schedule"][()])
            np.testing.assert_array_equal(c.samples, f["schedule_samples"][()])
            for r, path in enumerate(c.paths):
                np.testing.assert_array_equal(path, f[f"paths/robot_{r + 1}/coordination"][()])
            np.testing.assert_array_equal(c.field.activation,
                                          f["fields/coordination/activation"][()])
    assert f"makespan {c.makespan} steps" in out
    assert c.field.status == "equilibrium" and c.field.field == "coordination"
    check_schedule(c)
    # Without a file, the same schedule.
    np.testing.assert_array_equal(wenn.plan(CROSSING, mode="event").coordination.schedule,
                                  c.schedule)


def test_one_robot_or_coordination_off_has_no_coordination():
    assert wenn.plan(CASE1).coordination is None
    off = wenn.plan(CROSSING.replace("coordination polygons", "coordination off"))
    assert off.coordination is None and all(r.path is not None for r in off.robots)


@pytest.mark.parametrize("name,text,outcome,robots", [
    ("swap", SWAP, "blocked", ("robot_1", "robot_2")),
    # Both squares start on the same spot (each path alone is fine).
    ("same_start", CROSSING.replace("Start:\n2 6 0\n6 2 0", "Start:\n6 2 0\n6 2 0"),
     "start_collides", ("robot_1", "robot_2")),
])
def test_a_failed_coordination_says_why_as_the_command_line(tmp_path, name, text, outcome, robots):
    with open(tmp_path / f"{name}.ws", "w") as f:
        f.write(text)
    code, out, err = cli("plan", tmp_path / f"{name}.ws", "--mode", "event", "--out",
                         tmp_path / "cli.h5")
    assert code == 3, err
    p = wenn.plan(tmp_path / f"{name}.ws", mode="event", out=tmp_path / "py.h5")
    assert_same_files(tmp_path / "cli.h5", tmp_path / "py.h5")
    c = p.coordination
    assert c.outcome == outcome and c.robots == robots
    assert err == f"wenn: no coordinated schedule: {c.why}\n"
    assert c.schedule is None and c.samples is None and c.makespan is None
    with h5py.File(tmp_path / "py.h5", "r") as f:
        assert "schedule" not in f and "coordination" in f["fields"]


def test_case5_three_carlike_robots_as_the_command_line(tmp_path):
    # The one real case here (about 10 s each way): car-like paths resampled along their
    # Reeds-Shepp curves, a 3-D coordination space.
    case5 = os.path.join(SOURCE_DIR, "scenarios", "case5.ws")
    code, _, err = cli("plan", case5, "--mode", "event", "--out", tmp_path / "cli.h5")
    assert code == 0, err
    p = wenn.plan(case5, mode="event", out=tmp_path / "py.h5")
    assert_same_files(tmp_path / "cli.h5", tmp_path / "py.h5")
    assert p.coordination.outcome == "found" and len(p.coordination.paths) == 3
    check_schedule(p.coordination)


def test_max_memory_refuses_as_the_command_line(tmp_path):
    with open(tmp_path / "crossing.ws", "w") as f:
        f.write(CROSSING + "coordination_axes fine\n")
    ws = str(tmp_path / "crossing.ws")
    # 1K: the C-space already; 100K: the C-space fits (576 cells), the coordination
    # space of the two paths at one cell a sample does not; then a size that is no size.
    for limit, part in (("1K", "expected a field that fits in memory"),
                        ("100K", "the coordination space of 2 robots"),
                        ("8X", "expected a size in bytes")):
        with pytest.raises(ValueError) as e:
            wenn.plan(ws, max_memory=limit, out=tmp_path / "py.h5")
        assert part in str(e.value) and "max_memory" in str(e.value)
        code, _, err = cli("plan", ws, "--max-memory", limit, "--out", tmp_path / "cli.h5")
        assert code == 2 and err == f"wenn: {memory_message_at_the_command_line(str(e.value), ws, ws)}\n"
    assert sorted(os.listdir(tmp_path)) == ["crossing.ws"]
    # Bytes as an int; enough of them is no refusal.
    with pytest.raises(ValueError, match="over max_memory"):
        wenn.plan(ws, max_memory=100 << 10)
    assert wenn.plan(ws, max_memory=1 << 30).coordination.outcome == "found"
    with pytest.raises(ValueError, match="max_memory: expected a size in bytes"):
        wenn.plan(ws, max_memory=1.5)


def test_groups_have_a_field_each_and_robots_alone_none(tmp_path):
    # Two crossings far apart, and a fifth robot far from both: two groups with a field
    # each, as the run file names them, and one robot alone.
    squares = "Robots:\n5\n" + "Rectangle\n.5 -.5\n.5 .5\n-.5 .5\n-.5 -.5\n" * 5
    text = ("Workspace:\n0 40\n0 40\nObstacles:\n0\n" + squares +
            "Start:\n2 6 0\n6 2 0\n22 26 0\n26 22 0\n2 36 0\n"
            "Goal:\n10 6 0\n6 10 0\n30 26 0\n26 30 0\n10 36 0\n"
            "Settings:\nresolution 0.5\nprotective_layer 0\ncoordination polygons\n")
    p = wenn.plan(text, mode="event", out=tmp_path / "groups.h5")
    c = p.coordination
    assert c.outcome == "found"
    check_schedule(c)
    assert c.groups == (["robot_1", "robot_2"], ["robot_3", "robot_4"], ["robot_5"])
    assert c.field is None and [f.field for f in c.fields] == ["coordination_1", "coordination_2"]
    assert c.cells[4] is None
    with h5py.File(tmp_path / "groups.h5", "r") as f:
        text = lambda v: v.decode() if isinstance(v, bytes) else v  # fixed-length strings
        assert text(f["schedule"].attrs["groups"]) == "robot_1,robot_2;robot_3,robot_4;robot_5"
        for field, robots in zip(c.fields, c.groups):
            assert text(f[f"fields/{field.field}"].attrs["axes"]) == ",".join(robots)
            np.testing.assert_array_equal(field.activation,
                                          f[f"fields/{field.field}/activation"][()])
            for r, name in enumerate(robots):
                cells = c.cells[int(name.split("_")[1]) - 1]
                assert cells.shape == (field.activation.shape[r], 2)
                np.testing.assert_array_equal(cells, f[f"paths/{name}/coordination_cells"][()])
