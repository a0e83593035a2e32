"""--compress lz4 (docs/RUN_FILE.md, "Compression"): the same data as a raw run file,
read by h5py, h5dump, `wenn verify`, `wenn replay` and wenn.open; the wavefront log in
whole chunks through the shuffle and LZ4 filters; a clear refusal without the plugin."""

import os
import subprocess

import h5py
import numpy as np
import pytest
import wenn

from conftest import SOURCE_DIR, WENN_BINARY, cli, random_field, write_map

LZ4 = 32004


def datasets(f):
    out = {}
    f.visititems(lambda name, obj: out.__setitem__(name, obj) if isinstance(obj, h5py.Dataset)
                 else None)
    return out


def attributes(f):
    out = {}
    def visit(name, obj):
        for k, v in obj.attrs.items():
            out[(name, k)] = v
    visit("/", f)
    f.visititems(visit)
    del out[("/", "command_line")]
    return out


def assert_same_data(raw_path, lz4_path):
    with h5py.File(raw_path, "r") as raw, h5py.File(lz4_path, "r") as z:
        a, b = datasets(raw), datasets(z)
        assert a.keys() == b.keys()
        for name in a:
            assert a[name].dtype == b[name].dtype, name
            np.testing.assert_array_equal(a[name][()], b[name][()], err_msg=name)
        ra, za = attributes(raw), attributes(z)
        assert ra.keys() == za.keys()
        for k in ra:
            np.testing.assert_array_equal(ra[k], za[k], err_msg=str(k))


def log_filters(path, field="map"):
    """{dataset: (filter ids, chunk shape, stored chunks)} of a field's wavefront log."""
    out = {}
    with h5py.File(path, "r") as f:
        for name in ("neurons", "offsets"):
            ds = f[f"fields/{field}/wavefronts/{name}"]
            dcpl = ds.id.get_create_plist()
            ids = tuple(dcpl.get_filter(i)[0] for i in range(dcpl.get_nfilters()))
            out[name] = (ids, ds.chunks, ds.id.get_num_chunks() if ds.chunks else 0)
    return out


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    """A 1000 x 800 map, 20 % blocked (more than one 2^19-entry chunk of log), run raw and
    compressed, event stepper."""
    d = tmp_path_factory.mktemp("compression")
    occ, goal = random_field(np.random.default_rng(5), (1000, 800), 0.2)
    write_map(d / "m.map", occ)
    runs = {}
    for c in ("none", "lz4"):
        runs[c] = d / f"{c}.h5"
        code, _, err = cli("simulate", "--map", d / "m.map", "--goal", *goal, "--mode", "event",
                           "--compress", c, "--out", runs[c])
        assert code == 0, err
    return d, occ, goal, runs


def test_lz4_holds_the_raw_files_data(pair):
    _, _, _, runs = pair
    assert_same_data(runs["none"], runs["lz4"])


def test_the_log_is_chunked_through_shuffle_and_lz4_and_streamed_in_whole_chunks(pair):
    _, occ, _, runs = pair
    raw, z = log_filters(runs["none"]), log_filters(runs["lz4"])
    assert raw["neurons"][0] == () and raw["offsets"][0] == ()
    for name in ("neurons", "offsets"):
        ids, chunks, stored = z[name]
        assert ids == (h5py.h5z.FILTER_SHUFFLE, LZ4), name
        assert chunks == (1 << 19,), name
    with h5py.File(runs["lz4"], "r") as f:
        logged = f["fields/map/wavefronts/neurons"].shape[0]
    # One chunk a writer batch: the log was written as it grew, not at the end.
    assert logged > 1 << 19
    assert z["neurons"][2] == -(-logged // (1 << 19))
    assert os.path.getsize(runs["lz4"]) < os.path.getsize(runs["none"])


def test_the_occupancy_is_raw_in_a_raw_file_and_lz4_in_a_compressed_one(pair):
    _, occ, _, runs = pair
    for c, want in (("none", ()), ("lz4", (LZ4,))):
        with h5py.File(runs[c], "r") as f:
            ds = f["fields/map/occupancy"]
            dcpl = ds.id.get_create_plist()
            ids = tuple(dcpl.get_filter(i)[0] for i in range(dcpl.get_nfilters()))
            assert ids == want, c
            assert (ds.chunks is None) == (c == "none"), c
            np.testing.assert_array_equal(ds[...] != 0, occ, err_msg=c)


def test_verify_and_replay_read_it_as_the_raw_file(pair):
    d, _, _, runs = pair
    code, out, err = cli("verify", runs["lz4"])
    assert code == 0 and "equilibrium" in out, err
    for k in ("1", "57"):
        outs = []
        for c in ("none", "lz4"):
            code, out, err = cli("replay", runs[c], "--cycle", k)
            assert code == 0, err
            outs.append(out.replace(str(runs[c]), "RUN"))
        assert outs[0] == outs[1]
    code, _, err = cli("replay", runs["lz4"], "--cycle", "40", "--export", d / "k40.h5")
    assert code == 0, err
    rf = wenn.open(runs["lz4"])
    raw = wenn.open(runs["none"]).replay(33)
    state = rf.replay(33)
    for name in ("activation", "weights", "neurons", "offsets"):
        np.testing.assert_array_equal(getattr(state, name), getattr(raw, name), err_msg=name)


def test_h5dump_reads_it_without_being_told_where_the_plugin_is(pair):
    _, _, _, runs = pair
    env = {k: v for k, v in os.environ.items() if not k.startswith("HDF5_PLUGIN")}
    dumps = []
    for c in ("none", "lz4"):
        r = subprocess.run(["h5dump", "-d", "/fields/map/wavefronts/neurons", "-s", "524280",
                            "-c", "20", runs[c]], capture_output=True, text=True, env=env)
        assert r.returncode == 0, r.stderr
        dumps.append(r.stdout.split("DATASET", 1)[1])
    assert dumps[0] == dumps[1]
    r = subprocess.run(["h5dump", "-p", "-H", runs["lz4"]], capture_output=True, text=True,
                       env=env)
    assert "FILTER_ID 32004" in r.stdout and "PREPROCESSING SHUFFLE" in r.stdout


def no_plugin_env(tmp_path):
    empty = tmp_path / "no_plugins"
    empty.mkdir(exist_ok=True)
    return {**os.environ, "HDF5_PLUGIN_PATH": str(empty)}


def test_without_the_plugin_writing_is_refused_in_one_line_exit_2_no_file(tmp_path, rng):
    occ, goal = random_field(rng, (30, 20), 0.2)
    write_map(tmp_path / "m.map", occ)
    env = no_plugin_env(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    for args in (["simulate", "--map", tmp_path / "m.map", "--goal", *goal],
                 ["plan", os.path.join(SOURCE_DIR, "scenarios", "case1.ws")]):
        r = subprocess.run([WENN_BINARY, *map(str, args), "--compress", "lz4", "--out",
                            out / "r.h5"], capture_output=True, text=True, env=env)
        assert r.returncode == 2, r.stderr
        assert r.stderr.count("\n") == 1 and "hdf5-filter-plugin" in r.stderr, r.stderr
        assert "LZ4" in r.stderr
        assert os.listdir(out) == []
    # The same command with the plugin where libhdf5 looks by default.
    code, _, err = cli("simulate", "--map", tmp_path / "m.map", "--goal", *goal, "--compress",
                       "lz4", "--out", out / "r.h5")
    assert code == 0, err
    code, _, err = cli("simulate", "--map", tmp_path / "m.map", "--goal", *goal, "--compress",
                       "zstd", "--out", out / "z.h5")
    assert code == 2 and "--compress" in err


def test_without_the_plugin_reading_names_the_filter(pair, tmp_path):
    _, _, _, runs = pair
    env = no_plugin_env(tmp_path)
    for args in (["verify", runs["lz4"]], ["replay", runs["lz4"], "--cycle", "3"]):
        r = subprocess.run([WENN_BINARY, *map(str, args)], capture_output=True, text=True, env=env)
        assert r.returncode == 2, r.stderr
        assert r.stderr.count("\n") == 1, r.stderr
        # The first compressed dataset the reader meets: the occupancy.
        assert "/fields/map/occupancy is compressed with LZ4 (filter 32004)" in r.stderr
    # The raw file needs no plugin.
    r = subprocess.run([WENN_BINARY, "verify", str(runs["none"])], capture_output=True,
                       text=True, env=env)
    assert r.returncode == 0, r.stderr


def test_the_module_writes_and_reads_compressed_files(tmp_path, rng):
    occ, goal = random_field(rng, (40, 30), 0.25)
    for c in ("none", "lz4"):
        wenn.simulate(occ, goal, out=tmp_path / f"{c}.h5", compress=c)
    assert_same_data(tmp_path / "none.h5", tmp_path / "lz4.h5")
    assert log_filters(tmp_path / "lz4.h5")["neurons"][0] == (h5py.h5z.FILTER_SHUFFLE, LZ4)
    assert wenn.open(tmp_path / "lz4.h5").verify()
    with pytest.raises(ValueError, match="compress: expected none or lz4, got 'zstd'"):
        wenn.simulate(occ, goal, out=tmp_path / "z.h5", compress="zstd")
    assert not (tmp_path / "z.h5").exists()


def test_a_compressed_plan_verifies_and_holds_the_raw_plans_data(tmp_path):
    scenario = os.path.join(SOURCE_DIR, "scenarios", "case1.ws")
    for c in ("none", "lz4"):
        code, _, err = cli("plan", scenario, "--mode", "event", "--compress", c, "--out",
                           tmp_path / f"{c}.h5")
        assert code == 0, err
    assert_same_data(tmp_path / "none.h5", tmp_path / "lz4.h5")
    with h5py.File(tmp_path / "lz4.h5", "r") as f:
        fields = list(f["fields"])
    for field in fields:
        assert log_filters(tmp_path / "lz4.h5", field)["neurons"][0] == (
            h5py.h5z.FILTER_SHUFFLE, LZ4)
    code, _, err = cli("verify", tmp_path / "lz4.h5")
    assert code == 0, err
