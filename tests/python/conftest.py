"""Shared fixtures of the Python module's tests: where the build put things, a numpy
breadth-first search to check fields against, and a way to run the command line."""

import itertools
import os
import subprocess
from collections import deque

import numpy as np
import pytest

SOURCE_DIR = os.environ.get("WENN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
WENN_BINARY = os.environ.get("WENN_BINARY", os.path.join(SOURCE_DIR, "build", "wenn"))
BUILD_DIR = os.environ.get("WENN_BUILD_DIR", os.path.join(SOURCE_DIR, "build"))


def slot_offsets(rank, k):
    """The neighbourhood's slots in the run file's priority order (docs/RUN_FILE.md):
    by the number of non-zero entries, then lexicographically, -1 before +1."""
    out = []
    for nonzero in range(1, k + 1):
        for off in itertools.product((-1, 0, 1), repeat=rank):
            if sum(1 for o in off if o) == nonzero:
                out.append(off)
    return out


def bfs(occupancy, goal, k=1, periodic=None):
    """Grid distances from goal over the order-k neighbourhood, plus one; 0 where
    unreached or blocked. What the SAPF field must equal."""
    shape = occupancy.shape
    periodic = periodic or [False] * len(shape)
    act = np.zeros(shape, dtype=np.int32)
    act[goal] = 1
    queue = deque([goal])
    offsets = slot_offsets(len(shape), k)
    while queue:
        c = queue.popleft()
        for off in offsets:
            n = []
            for a, (ci, oi) in enumerate(zip(c, off)):
                v = ci + oi
                if periodic[a]:
                    v %= shape[a]
                elif not 0 <= v < shape[a]:
                    break
                n.append(v)
            else:
                n = tuple(n)
                if not occupancy[n] and act[n] == 0:
                    act[n] = act[c] + 1
                    queue.append(n)
    return act


def random_field(rng, shape, density):
    """A random occupancy with a free goal cell; the goal as a tuple."""
    occ = rng.random(shape) < density
    goal = tuple(int(rng.integers(0, d)) for d in shape)
    occ[goal] = False
    return occ, goal


def write_map(path, occ):
    """A Moving AI map of a 2-D occupancy indexed [x, y] (x the column)."""
    width, height = occ.shape
    with open(path, "w") as f:
        f.write(f"type octile\nheight {height}\nwidth {width}\nmap\n")
        for y in range(height):
            f.write("".join("@" if occ[x, y] else "." for x in range(width)) + "\n")


def cli(*args):
    """Runs the wenn binary; (exit code, stdout, stderr)."""
    r = subprocess.run([WENN_BINARY, *map(str, args)], capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


@pytest.fixture
def rng():
    return np.random.default_rng(20261216)


def memory_message_at_the_command_line(message, source, cli_source):
    """A memory-guard message of the module as the command line words it: the input
    named as there (a file for "occupancy") and --max-memory for max_memory."""
    if message.startswith("max_memory "):
        return "--max-memory " + message[len("max_memory "):]
    assert message.startswith(source), message
    return cli_source + message[len(source):].replace("over max_memory (", "over --max-memory (")
