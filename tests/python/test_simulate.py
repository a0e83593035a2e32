"""wenn.simulate: fields against a numpy BFS, sweep against event, arrays that view the
engine's memory, the run file against the command line's, errors, interruption."""

import ctypes
import gc
import os
import signal
import subprocess
import sys
import threading

import h5py
import numpy as np
import pytest
import wenn

from conftest import (bfs, cli, memory_message_at_the_command_line, random_field, slot_offsets,
                      write_map)


def check_weights(run, k, periodic=None):
    """Every active neuron but the goal has one adapted connection, to a neighbour one
    activation lower; the rest none."""
    act = run.activation
    shape = act.shape
    offsets = slot_offsets(len(shape), k)
    assert run.weights.shape == shape + (len(offsets),)
    periodic = periodic or [False] * len(shape)
    counts = run.weights.sum(axis=-1)
    for c in np.ndindex(shape):
        if act[c] <= 1:
            assert counts[c] == 0 and run.slots[c] == -1, c
            continue
        assert counts[c] == 1, c
        s = int(run.slots[c])
        assert run.weights[c][s] == 1 and run.connections[c] == s + 1
        n = tuple((ci + oi) % shape[a] if periodic[a] else ci + oi
                  for a, (ci, oi) in enumerate(zip(c, offsets[s])))
        assert act[n] == act[c] - 1, (c, n)


@pytest.mark.parametrize("shape,k,periodic", [
    ((37, 23), 1, None),
    ((37, 23), 2, None),
    ((9, 7, 8), 1, [False, False, True]),
    ((9, 7, 8), 2, None),
    ((5, 6, 4, 5), 1, [True, False, False, True]),
    ((5, 6, 4, 5), 3, None),
])
@pytest.mark.parametrize("mode", ["event", "sweep"])
def test_fields_equal_a_bfs(rng, shape, k, periodic, mode):
    for density in (0.0, 0.2, 0.4):
        occ, goal = random_field(rng, shape, density)
        run = wenn.simulate(occ, goal, mode=mode, neighbourhood=k, periodic=periodic, threads=2)
        expected = bfs(occ, goal, k, periodic)
        np.testing.assert_array_equal(run.activation, expected)
        assert run.status == "equilibrium"
        assert run.cycles == expected.max()
        assert run.active == np.count_nonzero(expected)
        check_weights(run, k, periodic)
        # Wavefront c: the neurons at distance c, ascending.
        for c in range(run.cycles):
            want = np.flatnonzero(expected.ravel() == c + 1)
            np.testing.assert_array_equal(run.wavefront(c), want)
        np.testing.assert_array_equal(run.occupancy, occ.astype(np.uint8))


def test_uint8_occupancy_and_non_contiguous_input(rng):
    occ, goal = random_field(rng, (30, 40), 0.3)
    a = wenn.simulate(occ, goal)
    b = wenn.simulate(occ.astype(np.uint8) * 7, goal)  # any non-zero byte blocks
    t = wenn.simulate(np.ascontiguousarray(occ.T).T, goal)  # Fortran order
    for r in (b, t):
        np.testing.assert_array_equal(r.activation, a.activation)


def test_sweep_equals_event(rng):
    for shape, k in (((64, 48), 2), ((10, 11, 12), 1), ((6, 5, 6, 5), 2)):
        occ, goal = random_field(rng, shape, 0.25)
        s = wenn.simulate(occ, goal, mode="sweep", neighbourhood=k)
        e = wenn.simulate(occ, goal, mode="event", neighbourhood=k)
        for name in ("activation", "weights", "slots", "neurons", "offsets"):
            np.testing.assert_array_equal(getattr(s, name), getattr(e, name), err_msg=name)
        assert s.attributes["mode"] == "sweep" and e.attributes["mode"] == "event"


def test_arrays_view_the_engine_and_outlive_the_run(rng):
    occ, goal = random_field(rng, (50, 40), 0.2)
    run = wenn.simulate(occ, goal)
    for name in ("activation", "weights", "slots", "occupancy", "neurons", "offsets"):
        assert np.shares_memory(getattr(run, name), getattr(run, name)), name
    assert np.shares_memory(run.wavefront(3), run.neurons)
    act, w, wave = run.activation, run.weights, run.wavefront(5)
    with pytest.raises(ValueError):
        act[0, 0] = 99  # read-only: the engine's state
    copies = act.copy(), w.copy(), wave.copy()
    del run
    gc.collect()
    # Other allocations would reuse freed memory: make some, then read the views.
    junk = [np.full(50 * 40, 7, dtype=np.int32) for _ in range(50)]
    np.testing.assert_array_equal(act, copies[0])
    np.testing.assert_array_equal(w, copies[1])
    np.testing.assert_array_equal(wave, copies[2])
    del junk


def test_wavefront_index_is_checked(rng):
    occ, goal = random_field(rng, (8, 8), 0.0)
    run = wenn.simulate(occ, goal)
    with pytest.raises(IndexError):
        run.wavefront(run.cycles)
    with pytest.raises(IndexError):
        run.wavefront(-1)


def read_all(path):
    """Every dataset and attribute of an HDF5 file, by path."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            for k, v in obj.attrs.items():
                out[f"{name}@{k}"] = v
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()]
        for k, v in f.attrs.items():
            out[f"@{k}"] = v
        f.visititems(visit)
    return out


def assert_same_files(a, b, ignore=("@command_line",)):
    fa, fb = read_all(a), read_all(b)
    assert set(fa) == set(fb)
    for key in fa:
        if key in ignore:
            continue
        va, vb = fa[key], fb[key]
        if isinstance(va, np.ndarray):
            assert va.dtype == vb.dtype, key
            np.testing.assert_array_equal(va, vb, err_msg=key)
        else:
            assert va == vb, key


@pytest.mark.parametrize("mode,k", [("event", 1), ("sweep", 2)])
def test_out_file_equals_the_command_lines(tmp_path, rng, mode, k):
    occ, goal = random_field(rng, (45, 31), 0.3)
    write_map(tmp_path / "m.map", occ)
    code, _, err = cli("simulate", "--map", tmp_path / "m.map", "--goal", *goal, "--mode", mode,
                       "--neighbourhood", k, "--threads", 1, "--out", tmp_path / "cli.h5")
    assert code == 0, err
    run = wenn.simulate(occ, goal, mode=mode, neighbourhood=k, threads=1, out=tmp_path / "py.h5")
    assert_same_files(tmp_path / "cli.h5", tmp_path / "py.h5")
    assert wenn.open(tmp_path / "py.h5").command_line.startswith("wenn.simulate from Python")
    with h5py.File(tmp_path / "py.h5", "r") as f:
        np.testing.assert_array_equal(f["fields/map/activation"][()], run.activation)
        np.testing.assert_array_equal(f["fields/map/weights"][()], run.connections)
    np.testing.assert_array_equal(run.slots, run.connections.astype(np.int16) - 1)
    code, out, err = cli("verify", tmp_path / "py.h5")
    assert code == 0 and out.startswith("verified: map"), err


def test_on_cycle_sees_every_cycle_and_can_stop(tmp_path, rng):
    occ, goal = random_field(rng, (40, 40), 0.1)
    full = wenn.simulate(occ, goal)
    seen = []
    run = wenn.simulate(occ, goal, on_cycle=lambda c, n: seen.append((c, n)))
    assert seen == [(c + 1, len(full.wavefront(c))) for c in range(full.cycles)]
    assert run.status == "equilibrium"

    out = tmp_path / "stopped.h5"
    run = wenn.simulate(occ, goal, out=out, on_cycle=lambda c, n: c < 5)
    assert run.status == "cancelled" and run.cycles == 5
    np.testing.assert_array_equal(run.activation, np.where(full.activation <= 5, full.activation, 0))
    assert os.listdir(tmp_path) == []


def test_max_cycles(rng):
    occ, goal = random_field(rng, (30, 30), 0.2)
    full = wenn.simulate(occ, goal)
    for k in (0, 1, full.cycles - 1, full.cycles):
        run = wenn.simulate(occ, goal, max_cycles=k)
        assert run.cycles == k and run.status == "cycle_budget"
    assert wenn.simulate(occ, goal, max_cycles=full.cycles + 1).status == "equilibrium"


@pytest.mark.parametrize("how", ["raise", "signal"])
def test_keyboard_interrupt_stops_the_run_and_leaves_no_file(tmp_path, rng, how):
    occ, goal = random_field(rng, (60, 60), 0.1)
    calls = []

    def on_cycle(c, n):
        calls.append(c)
        if c == 3:
            if how == "raise":
                raise KeyboardInterrupt
            # Ctrl-C, to this (the main) thread: sent to the process, it may land on a
            # stepper's thread, whose handler may run a cycle or two later.
            signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)
        return True

    with pytest.raises(KeyboardInterrupt):
        wenn.simulate(occ, goal, out=tmp_path / "run.h5", on_cycle=on_cycle)
    assert calls[-1] <= 4  # stopped between cycles, not at the end
    assert os.listdir(tmp_path) == []  # neither the file nor its temporary


def test_ctrl_c_without_on_cycle_stops_the_run_and_leaves_no_file(tmp_path):
    # Ctrl-C with the GIL released and no callback, in a Python process of its own: it
    # stops itself after the run's first wavefront (WENN_STOP_AT), the SIGINT is sent
    # there and delivered as it goes on, so it lands in the run for certain. Had the run
    # finished first, the file would be there.
    script = (
        "import os, sys, numpy as np, wenn\n"
        "try:\n"
        "    wenn.simulate(np.zeros((300, 300), dtype=bool), (0, 0), mode='sweep',\n"
        "                  out=sys.argv[1] + '/run.h5')\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', sorted(os.listdir(sys.argv[1])))\n")
    env = dict(os.environ, WENN_STOP_AT="wavefront=1")
    child = subprocess.Popen([sys.executable, "-c", script, str(tmp_path)], env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _, status = os.waitpid(child.pid, os.WUNTRACED)
    assert os.WIFSTOPPED(status), "the run ended before its first wavefront"
    # To the child's main thread (glibc's tgkill): sent to the process, the signal could
    # be taken by a stepper's thread after the main thread's check had passed.
    assert ctypes.CDLL(None, use_errno=True).tgkill(child.pid, child.pid, signal.SIGINT) == 0
    os.kill(child.pid, signal.SIGCONT)
    out, err = child.communicate(timeout=600)
    assert child.returncode == 0, err
    assert out == "interrupted []\n"
    assert os.listdir(tmp_path) == []


def test_other_exceptions_from_on_cycle_propagate(tmp_path, rng):
    occ, goal = random_field(rng, (20, 20), 0.0)

    def boom(c, n):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        wenn.simulate(occ, goal, out=tmp_path / "run.h5", on_cycle=boom)
    assert os.listdir(tmp_path) == []


def test_bad_input_raises_value_error_with_the_command_lines_message(tmp_path):
    occ = np.zeros((5, 3), dtype=bool)
    occ[2, 1] = True
    write_map(tmp_path / "m.map", occ)
    for goal, cli_goal in (((2, 1), (2, 1)), ((5, 0), (5, 0)), ((0, -1), (0, -1))):
        with pytest.raises(ValueError) as e:
            wenn.simulate(occ, goal)
        code, _, err = cli("simulate", "--map", tmp_path / "m.map", "--goal", *cli_goal,
                           "--out", tmp_path / "o.h5")
        assert code == 2
        # The same line but for what names the input: the map file, or "occupancy".
        assert err == f"wenn: {tmp_path / 'm.map'}{str(e.value)[len('occupancy'):]}\n"
    cases = [
        (dict(occupancy=occ.astype(np.float64), goal=(0, 0)), "expected a numpy array of bool or uint8"),
        (dict(occupancy=occ, goal=(0, 0, 0)), "has 3 coordinates, expected 2"),
        (dict(occupancy=occ, goal=(0.5, 0)), "goal: expected a tuple of integers"),
        (dict(occupancy=occ, goal=(0, 0), mode="fast"), "mode: expected sweep or event, got 'fast'"),
        (dict(occupancy=occ, goal=(0, 0), threads=0), "threads: expected a positive number"),
        (dict(occupancy=occ, goal=(0, 0), neighbourhood=3), "neighbourhood 3"),
        (dict(occupancy=occ, goal=(0, 0), periodic=[True]), "periodic flags: expected one per axis"),
        (dict(occupancy=occ, goal=(0, 0), max_cycles=-2), "max_cycles: expected a number >= 0"),
        (dict(occupancy=np.zeros((4, 2, 3), bool), goal=(4, 0, 0)),
         "goal (4, 0, 0) is off the grid, expected 0 <= i0 < 4, 0 <= i1 < 2 and 0 <= i2 < 3"),
        (dict(occupancy=occ, goal=(0, 0), out=tmp_path / "no_such_dir" / "r.h5"), "no_such_dir"),
    ]
    for kwargs, message in cases:
        with pytest.raises(ValueError, match=None) as e:
            wenn.simulate(**kwargs)
        assert message in str(e.value), (kwargs, str(e.value))
        assert "\n" not in str(e.value)
    assert sorted(os.listdir(tmp_path)) == ["m.map"]


def test_a_field_over_the_available_memory_is_refused_before_it_is_allocated():
    # 2^31 cells (calloc'd, so untouched) at about 24 bytes a neuron: far more than any
    # machine these tests run on has free.
    occ = np.zeros((1 << 16, 1 << 15), dtype=bool)
    with pytest.raises(ValueError) as e:
        wenn.simulate(occ, (0, 0))
    assert str(e.value).startswith("occupancy: expected a field that fits in memory, got "
                                   "2147483648 cells")


def test_max_memory_refuses_as_the_command_line(tmp_path):
    occ = np.zeros((64, 48), dtype=bool)
    write_map(tmp_path / "m.map", occ)
    for limit in ("16K", "0", "8X"):
        with pytest.raises(ValueError) as e:
            wenn.simulate(occ, (3, 4), max_memory=limit, out=tmp_path / "py.h5")
        assert "max_memory" in str(e.value)
        code, _, err = cli("simulate", "--map", tmp_path / "m.map", "--goal", 3, 4,
                           "--max-memory", limit, "--out", tmp_path / "cli.h5")
        # The same line, but for what names the input and the limit.
        expected = memory_message_at_the_command_line(str(e.value), "occupancy",
                                                      str(tmp_path / "m.map"))
        assert code == 2 and err == f"wenn: {expected}\n"
    assert sorted(os.listdir(tmp_path)) == ["m.map"]
    # 3072 cells at about 21 bytes: refused under 48K as bytes, run under 1 MiB.
    with pytest.raises(ValueError, match=r"over max_memory \("):
        wenn.simulate(occ, (3, 4), max_memory=48 << 10)
    assert wenn.simulate(occ, (3, 4), max_memory="1M").status == "equilibrium"
    assert wenn.simulate(occ, (3, 4), max_memory=1 << 20).status == "equilibrium"
    with pytest.raises(ValueError, match="max_memory: expected a size in bytes"):
        wenn.simulate(occ, (3, 4), max_memory=True)
