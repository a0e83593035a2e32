"""wenn.plan against `wenn plan`: the same run file, paths as arrays, the same errors."""

import os

import h5py
import numpy as np
import pytest
import wenn

from conftest import SOURCE_DIR, cli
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
    for name in ("truncated.ws", "nan_vertex.ws", "no_goal.ws"):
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
