"""The module as installed and as editors see it: `cmake --install` puts it where
Debian's Python looks, and the type stub names exactly what the module has."""

import ast
import os
import subprocess
import sys
import sysconfig

import pytest

import wenn

from conftest import BUILD_DIR, SOURCE_DIR


def test_install_puts_the_module_where_debians_python_finds_it(tmp_path):
    r = subprocess.run(["cmake", "--install", BUILD_DIR, "--prefix", str(tmp_path),
                        "--component", "python"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rel = f"lib/python3.{sys.version_info.minor}/dist-packages"
    installed = sorted(os.listdir(tmp_path / rel))
    assert installed == [os.path.basename(wenn.__file__), "wenn.pyi"]
    # With the default prefix that is /usr/local/..., on Debian's sys.path.
    assert f"/usr/local/{rel}" in sys.path
    r = subprocess.run(["/usr/bin/python3", "-c", "import wenn; print(wenn.__file__)"],
                       capture_output=True, text=True,
                       env={**os.environ, "PYTHONPATH": str(tmp_path / rel)})
    assert r.returncode == 0 and r.stdout.startswith(str(tmp_path / rel)), r.stderr


def stub_names():
    with open(os.path.join(SOURCE_DIR, "python", "wenn.pyi")) as f:
        tree = ast.parse(f.read())
    names = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names[node.name] = {n.name if isinstance(n, ast.FunctionDef) else n.target.id
                                for n in node.body
                                if isinstance(n, (ast.FunctionDef, ast.AnnAssign))}
        elif isinstance(node, ast.FunctionDef):
            names[node.name] = None
        elif isinstance(node, ast.AnnAssign):
            names[node.target.id] = None
    return names


def test_the_stub_names_what_the_module_has():
    stub = stub_names()
    public = {n for n in dir(wenn) if not n.startswith("_")} | {"__version__"}
    assert set(stub) - {"PathLike"} == public
    for name, members in stub.items():
        if members is None or name == "VerifyError":
            continue
        cls = getattr(wenn, name)
        have = {n for n in vars(cls) if not n.startswith("_")}
        for base in cls.__mro__[1:]:
            have -= {n for n in vars(base) if not n.startswith("_")}
        assert members == have, name


def test_docstrings():
    for name in ("simulate", "open", "plan"):
        assert len(getattr(wenn, name).__doc__) > 80, name
    for cls in (wenn.State, wenn.Run, wenn.RunFile):
        assert cls.__doc__


def test_logs_are_quiet_unless_wenn_log_level_asks():
    code = f"import wenn; wenn.plan({os.path.join(SOURCE_DIR, 'scenarios', 'case1.ws')!r})"
    env = {k: v for k, v in os.environ.items() if k != "WENN_LOG_LEVEL"}
    quiet = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True, env=env)
    assert quiet.returncode == 0 and quiet.stdout == "" and quiet.stderr == "", quiet.stderr
    loud = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True,
                          env={**env, "WENN_LOG_LEVEL": "info"})
    assert loud.returncode == 0 and "wenn: [info] plan: robot_1: building the C-space" in loud.stderr
    bad = subprocess.run(["/usr/bin/python3", "-c", "import wenn"], capture_output=True, text=True,
                         env={**env, "WENN_LOG_LEVEL": "chatty"})
    assert bad.returncode != 0 and "WENN_LOG_LEVEL is 'chatty'" in bad.stderr


@pytest.mark.parametrize("kind,exception,message", [
    ("logic_error", RuntimeError, "internal error: an invariant broke"),
    ("runtime_error", RuntimeError, "internal error: an invariant broke"),
    ("input_error", ValueError, "an invariant broke"),
    ("run_file_error", ValueError, "an invariant broke"),
    ("run_file_write_error", OSError, "an invariant broke"),
    ("bad_alloc", MemoryError, None),
])
def test_errors_map_to_their_python_exceptions(kind, exception, message):
    # wenn._throw raises the C++ error through the module's one translator: our bugs
    # (logic_error, any other std::exception) are RuntimeError, the user's ValueError, a
    # write the system refused (a full disk, exit 5 at the command line) OSError.
    with pytest.raises(Exception) as e:
        wenn._throw(kind, "an invariant broke")
    assert type(e.value) is exception
    if message is not None:
        assert str(e.value) == message
