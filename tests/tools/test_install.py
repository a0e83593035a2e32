#!/usr/bin/python3
"""`cmake --install` into a fresh prefix, and examples/own_model built against it.

Usage: /usr/bin/python3 test_install.py BUILD_DIR SOURCE_DIR CMAKE [unittest options]

Installs the build into a temporary prefix, then checks what is installed (no path of
the source or build tree in any file; the headers exactly those of the libraries'
include/ folders, and they compile from the prefix alone), configures and builds
examples/own_model with find_package(wenn) from that prefix only, runs it, and checks
its run file independently: the sweep's and the event stepper's fields are the same
bit for bit, every neuron follows the leaky model's rule as stated in its header, the
installed `wenn replay` prints the same wavefront table for both, and `wenn replay
--cycle` and `wenn verify`, which need SAPF's encoding, refuse the file by name.
The installed `wenn plan --figures` draws with the installed viewer.
"""
import os
import shutil
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True  # importing processes writes no __pycache__ here
from processes import checked, run  # noqa: E402


import h5py
import numpy as np

BUILD = SOURCE = CMAKE = None
# The public headers are the include/ folders of the installed libraries.
LIBRARY_DIRS = ["engine", "runfile"] + [
    "models/" + m
    for m in ["sapf", "maps", "geometry", "scenario", "planning", "kinematics", "coordination"]
]




class Installed(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="wenn_install_")
        # Removed even when the set-up fails part way.
        cls.addClassCleanup(shutil.rmtree, cls.tmp, True)
        cls.prefix = os.path.join(cls.tmp, "prefix")
        checked([CMAKE, "--install", BUILD, "--prefix", cls.prefix])
        # A clean environment: nothing but the prefix can lead CMake to wenn.
        env = {k: v for k, v in os.environ.items() if not k.startswith("CMAKE_")}
        env.pop("wenn_DIR", None)
        cls.example_build = os.path.join(cls.tmp, "own_model_build")
        checked([CMAKE, "-S", os.path.join(SOURCE, "examples", "own_model"),
                 "-B", cls.example_build, "-DCMAKE_BUILD_TYPE=Release",
                 "-DCMAKE_PREFIX_PATH=" + cls.prefix,
                 "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF"], env=env)
        cls.example_compile = checked([CMAKE, "--build", cls.example_build, "--parallel", "1"],
                                      env=env)
        cls.run_file = os.path.join(cls.tmp, "leaky.h5")
        cls.example = run([os.path.join(cls.example_build, "own_model"), cls.run_file])
        cls.wenn = os.path.join(cls.prefix, "bin", "wenn")

    # --- what is installed -------------------------------------------------------------

    def test_the_command_viewer_libraries_and_package_are_installed(self):
        for rel in ["bin/wenn", "bin/wenn-view", "share/wenn/viewer/wenn_view.py",
                    "lib/cmake/wenn/wennConfig.cmake", "lib/cmake/wenn/wennConfigVersion.cmake",
                    "lib/cmake/wenn/wennTargets.cmake", "lib/libwenn_engine.a",
                    "lib/libwenn_runfile.a",
                    "include/wenn/engine/neuron_model.hpp", "include/wenn/runfile/run_file.hpp",
                    "include/wenn/sapf/sapf.hpp"]:
            self.assertTrue(os.path.exists(os.path.join(self.prefix, rel)), rel)
        # The replay page with the one npm package it loads, none of the tests' ones.
        for rel in ["share/wenn/viewer/web/index.html", "share/wenn/viewer/web/replay.js",
                    "share/wenn/viewer/web/node_modules/h5wasm/dist/esm/hdf5_hl.js",
                    "share/wenn/viewer/wennview/serve.py"]:
            self.assertTrue(os.path.exists(os.path.join(self.prefix, rel)), rel)
        self.assertEqual(os.listdir(os.path.join(self.prefix, "share/wenn/viewer/web/node_modules")),
                         ["h5wasm"])
        help_text = checked([self.wenn, "--help"]).stdout
        self.assertIn("simulate", help_text)
        self.assertIn("usage: wenn_view",
                      checked([os.path.join(self.prefix, "bin", "wenn-view"), "--help"]).stdout)

    def test_no_file_names_the_source_or_build_tree(self):
        needles = [os.path.realpath(SOURCE).encode(), os.path.realpath(BUILD).encode()]
        for root, _, files in os.walk(self.prefix):
            for name in files:
                path = os.path.join(root, name)
                if os.path.islink(path):
                    continue
                with open(path, "rb") as f:
                    data = f.read()
                for n in needles:
                    self.assertNotIn(n, data, f"{path} holds {n.decode()}")

    def test_the_headers_are_the_public_ones_and_compile_from_the_prefix(self):
        expected = set()
        for d in LIBRARY_DIRS:
            inc = os.path.join(SOURCE, d, "include")
            for root, _, files in os.walk(inc):
                expected |= {os.path.relpath(os.path.join(root, f), inc)
                             for f in files if f.endswith(".hpp")}
        inc = os.path.join(self.prefix, "include")
        installed = set()
        for root, _, files in os.walk(inc):
            installed |= {os.path.relpath(os.path.join(root, f), inc) for f in files}
        self.assertEqual(installed, expected)
        # One translation unit including every installed header from the prefix alone: a
        # header that includes one not installed (engine/src, runfile/src, tools/) fails
        # here. (A unit per header would also catch a header's missing includes, at 30 s
        # instead of 3.)
        unit = os.path.join(self.tmp, "all_headers.cpp")
        with open(unit, "w") as f:
            f.writelines(f'#include "{h}"\n' for h in sorted(installed))
        checked(["c++", "-std=c++20", "-fsyntax-only", "-Wall", "-Wextra", "-Werror",
                 "-I", inc, "-isystem", "/usr/include/eigen3", unit])

    def test_the_example_found_the_installed_package(self):
        with open(os.path.join(self.example_build, "CMakeCache.txt")) as f:
            cache = f.read()
        self.assertIn("wenn_DIR:PATH=" + os.path.join(self.prefix, "lib", "cmake", "wenn"),
                      cache)
        self.assertNotIn("warning", self.example_compile.stdout + self.example_compile.stderr)

    # --- the example and its run file ----------------------------------------------------

    def test_the_example_runs_and_its_steppers_agree(self):
        self.assertEqual(self.example.returncode, 0, self.example.stderr)
        self.assertIn("sweep and event agree bit for bit", self.example.stdout)
        with h5py.File(self.run_file, "r") as f:
            s, e = f["fields/sweep"], f["fields/event"]
            self.assertEqual(s.attrs["mode"], b"sweep")
            self.assertEqual(e.attrs["mode"], b"event")
            for name in ["occupancy", "activation", "weights", "wavefronts/neurons",
                         "wavefronts/offsets"]:
                a, b = s[name][()], e[name][()]
                self.assertEqual(a.dtype, b.dtype, name)
                self.assertEqual(a.tobytes(), b.tobytes(), name)
            self.assertEqual(s["activation"].dtype, np.float32)
            self.assertEqual(s["weights"].dtype, np.float32)

    def test_every_neuron_follows_the_leaky_rule(self):
        # The rule of leaky_model.hpp, checked wavefront by wavefront from the file: a
        # source has its input as activation (wavefront 0); any other neuron turns active
        # in the cycle after its first neighbour did, with leak times the strongest
        # active neighbour, and weights leak x each active neighbour (0 for the others),
        # if that reaches the threshold; a neuron that stays at rest never reached it.
        with h5py.File(self.run_file, "r") as f:
            leak, threshold = (np.float32(v) for v in f["leaky_model"][()])
            g = f["fields/sweep"]
            W, H = (int(d) for d in g.attrs["dims"])
            occ = g["occupancy"][()].reshape(W, H).astype(bool)
            x = g["activation"][()].reshape(W, H)
            w = g["weights"][()].reshape(W, H, -1)
            neurons = g["wavefronts/neurons"][()]
            offsets = g["wavefronts/offsets"][()]
        self.assertGreater(len(offsets) - 1, 10)
        when = np.full((W, H), -1)  # the wavefront each neuron turned active in
        for k in range(len(offsets) - 1):
            for i in neurons[offsets[k]:offsets[k + 1]]:
                when[i // H, i % H] = k
        self.assertTrue(((when >= 0) == (x > 0)).all(), "active neurons are the wavefronts'")
        self.assertFalse((occ & (when >= 0)).any(), "an obstacle turned active")

        def neighbours(a, b):
            for da, db in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                if 0 <= a + da < W and 0 <= b + db < H:
                    yield a + da, b + db

        sources = 0
        rested_next_to_wave = 0
        for a in range(W):
            for b in range(H):
                if occ[a, b]:
                    continue
                k = when[a, b]
                if k == 0:
                    sources += 1
                    self.assertEqual(x[a, b], np.round(x[a, b]))
                    self.assertGreaterEqual(x[a, b], 1)
                    self.assertTrue((w[a, b] == 0).all())
                    continue
                # The neighbours active in the cycle before it turned (all, if it never did).
                before = [n for n in neighbours(a, b) if 0 <= when[n] and (k < 0 or when[n] < k)]
                drives = sorted(leak * x[n] for n in before)
                if k < 0:
                    # At rest: no neighbour, at any time, delivered the threshold.
                    self.assertTrue(all(d < threshold for d in drives), (a, b))
                    self.assertTrue((w[a, b] == 0).all(), (a, b))
                    rested_next_to_wave += bool(drives)
                    continue
                self.assertEqual(max(when[n] for n in before), k - 1, (a, b))
                earlier = [leak * x[n] for n in before if when[n] < k - 1]
                self.assertTrue(all(d < threshold for d in earlier), f"({a}, {b}) turned late")
                self.assertEqual(x[a, b], drives[-1], (a, b))
                self.assertGreaterEqual(x[a, b], threshold)
                self.assertEqual(sorted(v for v in w[a, b] if v != 0), drives, (a, b))
        self.assertGreaterEqual(sources, 2)
        self.assertGreater(rested_next_to_wave, 0, "the threshold never stopped the wave")

    def test_wenn_replay_reads_it_and_what_needs_sapf_refuses_it_by_name(self):
        tables = {}
        for field in ["sweep", "event"]:
            p = checked([self.wenn, "replay", self.run_file, "--field", field])
            lines = p.stdout.splitlines()
            self.assertIn(f"field {field}: 96 x 64 (x, y), {field} stepper", lines[0])
            tables[field] = lines[1:]
        self.assertEqual(tables["sweep"], tables["event"])
        with h5py.File(self.run_file, "r") as f:
            C = int(f["fields/sweep"].attrs["cycles"])
        self.assertIn(f"{C} wavefronts", checked(
            [self.wenn, "replay", self.run_file, "--field", "sweep"]).stdout.splitlines()[0])

        what = "float32 activations and dense weights (float32, 4 per neuron)"
        p = run([self.wenn, "replay", self.run_file, "--field", "sweep", "--cycle", "3"])
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertIn("field 'sweep' holds " + what, p.stderr)
        self.assertIn("--cycle", p.stderr)
        p = run([self.wenn, "verify", self.run_file])
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
        self.assertRegex(p.stderr, r"/fields/(sweep|event) holds " + what.replace("(", r"\(")
                         .replace(")", r"\)"))

    def test_the_installed_plan_draws_with_the_installed_viewer(self):
        # The binary looks for the viewer beside itself only (bin/../share/wenn/viewer):
        # figures here mean the installed copy drew them.
        out = os.path.join(self.tmp, "case1.h5")
        figures = os.path.join(self.tmp, "case1_figures")
        checked([self.wenn, "plan", os.path.join(SOURCE, "scenarios", "case1.ws"), "--out", out,
                 "--figures", figures])
        self.assertTrue(os.path.getsize(os.path.join(figures, "path.png")) > 0)


if __name__ == "__main__":
    BUILD, SOURCE, CMAKE = sys.argv[1:4]
    unittest.main(argv=[sys.argv[0]] + sys.argv[4:])
