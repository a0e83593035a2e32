"""wenn.open: fields and attributes, replay at every cycle against a run stopped there,
verification, and the command line's errors."""

import shutil

import h5py
import numpy as np
import pytest
import wenn

from conftest import SOURCE_DIR, cli, random_field


def test_replay_at_every_cycle_equals_a_run_stopped_there(tmp_path, rng):
    for shape, k, periodic in (((23, 17), 2, None), ((7, 6, 9), 1, [False, False, True])):
        occ, goal = random_field(rng, shape, 0.3)
        path = tmp_path / "run.h5"
        full = wenn.simulate(occ, goal, neighbourhood=k, periodic=periodic, out=path)
        rf = wenn.open(path)
        assert rf.fields == ["map"]
        assert rf.replay().cycles == full.cycles
        for K in range(full.cycles + 1):
            state = rf.replay(K)
            run = wenn.simulate(occ, goal, neighbourhood=k, periodic=periodic, max_cycles=K)
            assert state.cycles == run.cycles == K
            for name in ("activation", "weights", "slots", "connections", "occupancy", "neurons",
                         "offsets"):
                np.testing.assert_array_equal(getattr(state, name), getattr(run, name),
                                              err_msg=f"{name} at K={K}")
            for c in range(K):
                np.testing.assert_array_equal(state.wavefront(c), run.wavefront(c))
        assert np.shares_memory(state.activation, state.activation)


def test_the_wavefront_log_is_uint32_as_the_file_stores_it(tmp_path, rng):
    # simulate's log, the file's dataset and a replayed state: one dtype, one content.
    occ, goal = random_field(rng, (31, 29), 0.25)
    run = wenn.simulate(occ, goal, neighbourhood=2, out=tmp_path / "r.h5")
    state = wenn.open(tmp_path / "r.h5").replay()
    with h5py.File(tmp_path / "r.h5", "r") as f:
        stored = f["fields/map/wavefronts/neurons"][...]
    assert run.neurons.dtype == state.neurons.dtype == stored.dtype == np.uint32
    assert run.wavefront(2).dtype == np.uint32
    np.testing.assert_array_equal(run.neurons, stored)
    np.testing.assert_array_equal(state.neurons, stored)


def test_attributes(tmp_path, rng):
    occ, goal = random_field(rng, (12, 5, 6), 0.2)
    wenn.simulate(occ, goal, mode="sweep", threads=1, periodic=[False, False, True],
                  out=tmp_path / "r.h5")
    rf = wenn.open(tmp_path / "r.h5")
    a = rf.attributes()
    assert a["dims"] == (12, 5, 6) and a["periodic"] == (False, False, True)
    assert a["goal"] == goal and a["mode"] == "sweep" and a["threads"] == 1
    assert a["axes"] == "a0,a1,a2" and a["neighbourhood"] == "k<=1"
    with h5py.File(tmp_path / "r.h5", "r") as f:
        assert a["cycles"] == f["fields/map"].attrs["cycles"]
    assert rf.scenario is None and rf.format_version == 3
    assert rf.attributes("map") == a


def test_verify_passes_and_names_the_first_difference_as_the_command_line(tmp_path, rng):
    occ, goal = random_field(rng, (30, 20), 0.2)
    path = tmp_path / "r.h5"
    wenn.simulate(occ, goal, out=path)
    lines = wenn.open(path).verify()
    code, out, _ = cli("verify", path)
    assert code == 0 and lines == out.splitlines()
    with h5py.File(path, "r+") as f:
        a = f["fields/map/activation"]
        i = np.unravel_index(np.argmax(a[()]), a.shape)
        a[i] = a[i] + 1
    with pytest.raises(wenn.VerifyError) as e:
        wenn.open(path).verify()
    code, _, err = cli("verify", path)
    assert code == 4 and err == f"wenn verify: {e.value}\n"
    assert "activation of neuron" in str(e.value)


def test_bad_files_raise_the_command_lines_message(tmp_path, rng):
    bad = SOURCE_DIR + "/tests/bad_inputs"
    for name in ("junk.h5", "damaged_field_names.h5"):
        shutil.copy(f"{bad}/{name}", tmp_path / name)
        with pytest.raises(ValueError) as e:
            f = wenn.open(tmp_path / name)
            f.replay()  # a file may open and fail on its fields
        code, _, err = cli("replay", tmp_path / name)
        assert code == 2 and err == f"wenn: {e.value}\n"
    with pytest.raises(ValueError) as e:
        wenn.open(tmp_path / "missing.h5")
    code, _, err = cli("replay", tmp_path / "missing.h5")
    assert code == 2 and err == f"wenn: {e.value}\n"

    occ, goal = random_field(rng, (10, 10), 0.0)
    wenn.simulate(occ, goal, out=tmp_path / "r.h5")
    rf = wenn.open(tmp_path / "r.h5")
    C = rf.replay().cycles
    with pytest.raises(ValueError) as e:
        rf.replay(C + 1)
    code, _, err = cli("replay", tmp_path / "r.h5", "--cycle", C + 1)
    assert code == 2 and err == f"wenn: --{e.value}\n"  # "--cycle K" there, "cycle K" here
    with pytest.raises(ValueError, match="no field 'nope'; the file has: map"):
        rf.replay(field="nope")
