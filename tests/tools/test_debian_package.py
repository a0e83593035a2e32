#!/usr/bin/python3
"""`cpack -G DEB` on the build, the packages unpacked into a scratch root and run there.

Usage: /usr/bin/python3 test_debian_package.py BUILD_DIR SOURCE_DIR CPACK [unittest options]

Makes the Debian packages (wenn, python3-wenn and wenn-dev) into a temporary folder,
checks that the Depends of wenn and python3-wenn name the Debian package of every shared
library their ELF files load (found here with readelf, ldconfig and dpkg -S, not with dpkg-shlibdeps, which made
the field), unpacks them with `dpkg -x` into a scratch root and runs `wenn --help`, a simulation and
a plan with figures from there (the unpacked binary finds its own viewer), and imports
the unpacked Python module.
"""
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

BUILD = SOURCE = CPACK = None


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, **kw)


def checked(args, **kw):
    p = run(args, **kw)
    if p.returncode != 0:
        raise AssertionError(f"{' '.join(args)} exited {p.returncode}:\n{p.stdout}\n{p.stderr}")
    return p


def control(deb, field):
    return checked(["dpkg-deb", "-f", deb, field]).stdout.strip()


def package_names(depends):
    """The package names of a Depends field: 'libc6 (>= 2.35), a | b' -> {libc6, a, b}."""
    names = set()
    for alternatives in depends.split(","):
        for a in alternatives.split("|"):
            if a.strip():
                names.add(a.split("(")[0].strip())
    return names


def package_of(soname):
    """The installed Debian package of the shared library soname, as the dynamic loader
    finds it (ldconfig's cache): dpkg knows it under /lib or /usr/lib (merged /usr)."""
    cache = checked(["ldconfig", "-p"]).stdout
    m = re.search(r"^\s*" + re.escape(soname) + r" \(libc6,x86-64[^)]*\) => (\S+)$", cache,
                  re.MULTILINE)
    if not m:
        raise AssertionError(f"the loader does not find {soname}")
    path = m.group(1)
    twin = path[4:] if path.startswith("/usr/") else "/usr" + path
    for candidate in [path, twin]:
        p = run(["dpkg", "-S", candidate])
        if p.returncode == 0:
            return p.stdout.split(":")[0]
    raise AssertionError(f"no package holds {path}")


def names_of(pkg):
    """The package and the virtual packages it provides (libspdlog1.10 provides
    libspdlog1.10-fmt9, the name its shlibs file gives dependants)."""
    provides = checked(["dpkg-query", "-W", "-f=${Provides}", pkg]).stdout
    return {pkg} | package_names(provides)


class DebianPackage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="wenn_deb_")
        # Removed even when the set-up fails part way.
        cls.addClassCleanup(shutil.rmtree, cls.tmp, True)
        out = os.path.join(cls.tmp, "packages")
        checked([CPACK, "-G", "DEB", "--config", os.path.join(BUILD, "CPackConfig.cmake"),
                 "-B", out], cwd=cls.tmp)
        cls.runtime = glob.glob(os.path.join(out, "wenn_*.deb"))
        cls.python = glob.glob(os.path.join(out, "python3-wenn_*.deb"))
        cls.dev = glob.glob(os.path.join(out, "wenn-dev_*.deb"))
        cls.root = os.path.join(cls.tmp, "root")
        for deb in cls.runtime + cls.python + cls.dev:
            checked(["dpkg", "-x", deb, cls.root])
        cls.module = glob.glob(
            os.path.join(cls.root, "usr", "lib", "python3*", "dist-packages", "wenn*.so"))

    def test_three_packages_named_and_versioned(self):
        for debs, name in [(self.runtime, "wenn"), (self.python, "python3-wenn"),
                           (self.dev, "wenn-dev")]:
            self.assertEqual(len(debs), 1, debs)
            self.assertEqual(control(debs[0], "Package"), name)
        with open(os.path.join(SOURCE, "CMakeLists.txt")) as f:
            version = re.search(r"project\(wenn VERSION (\S+)", f.read()).group(1)
        for deb in self.runtime + self.python + self.dev:
            self.assertRegex(control(deb, "Version"), "^" + re.escape(version) + r"(\+native)?$")

    def test_depends_name_every_library_the_binaries_load(self):
        self.assertEqual(len(self.module), 1, self.module)
        for deb, elf in [(self.runtime[0], os.path.join(self.root, "usr", "bin", "wenn")),
                         (self.python[0], self.module[0])]:
            depends = package_names(control(deb, "Depends"))
            needed = set(re.findall(r"\(NEEDED\)\s+Shared library: \[(.+?)\]",
                                    checked(["readelf", "-d", elf]).stdout))
            self.assertIn("libtbb.so.12", needed)
            for soname in sorted(needed):
                self.assertTrue(names_of(package_of(soname)) & depends,
                                f"{elf}: {soname} ({package_of(soname)}): Depends is {depends}")
        # The module loads into one Python only, and hands out numpy arrays.
        depends = control(self.python[0], "Depends")
        minor = sys.version_info.minor
        self.assertIn(f"cpython-3{minor}", os.path.basename(self.module[0]))
        self.assertIn(f"python3 (>= 3.{minor})", depends)
        self.assertIn(f"python3 (<< 3.{minor + 1})", depends)
        self.assertIn("python3-numpy", package_names(depends))

    def test_the_dev_package_depends_on_what_its_config_finds(self):
        depends = package_names(control(self.dev[0], "Depends"))
        for pkg in ["libhdf5-dev", "libspdlog-dev", "libeigen3-dev", "libboost-dev"]:
            self.assertIn(pkg, depends)
        configs = glob.glob(os.path.join(self.root, "usr", "lib", "**", "wennConfig.cmake"),
                            recursive=True)
        self.assertEqual(len(configs), 1, configs)

    def test_wenn_runs_from_the_unpacked_root(self):
        wenn = os.path.join(self.root, "usr", "bin", "wenn")
        # The package ships no shared library of its own: the system's are the ones in
        # Depends, so the binary runs without LD_LIBRARY_PATH.
        self.assertEqual(glob.glob(os.path.join(self.root, "usr", "lib", "**", "*.so*"),
                                   recursive=True), self.module)
        p = checked([wenn, "--help"])
        for command in ["simulate", "plan", "replay", "verify", "rs"]:
            self.assertIn(command, p.stdout)
        out = os.path.join(self.tmp, "default.h5")
        p = checked([wenn, "simulate", "--map", os.path.join(SOURCE, "scenarios", "maps",
                                                             "default.map"),
                     "--goal", "8", "8", "--out", out])
        self.assertTrue(os.path.isfile(out))
        checked([wenn, "verify", out])
        figures = os.path.join(self.tmp, "figures")
        checked([wenn, "plan", os.path.join(SOURCE, "scenarios", "case1.ws"),
                 "--out", os.path.join(self.tmp, "case1.h5"), "--figures", figures])
        self.assertGreater(os.path.getsize(os.path.join(figures, "path.png")), 0)

    def test_the_module_imports_from_the_unpacked_root(self):
        where = os.path.dirname(self.module[0])
        p = checked(["/usr/bin/python3", "-c", "import wenn; print(wenn.__file__)"],
                    env={**os.environ, "PYTHONPATH": where})
        self.assertEqual(p.stdout.strip(), self.module[0])


if __name__ == "__main__":
    BUILD, SOURCE, CPACK = sys.argv[1:4]
    unittest.main(argv=[sys.argv[0]] + sys.argv[4:])
