#!/usr/bin/python3
"""What the replay page must show, from `wenn replay` and h5py: the reference of
tests/tools/test_replay_page.mjs, which compares it with the page in a browser.

  replay_page_reference.py state WENN RUN.h5 FIELD K H V FLIP FIXED OUTDIR [BLOCK]
      the state at cycle K from `wenn replay --cycle K --export` (and K-1, for the
      wavefront of cycle K), one character per pixel of the page's view (axis H across,
      V down, or up when FLIP is 1; the other axes at FIXED, a JSON list; with BLOCK s,
      a pixel per s x s neurons, the neuron at multiples of s on both axes):
      o obstacle, f the wavefront of cycle K, a active before it, r at rest; and the
      active count and last wavefront's size from `wenn replay --cycle K --csv`
  replay_page_reference.py neuron EXPORT.h5 FIELD X,Y[,...]
      activation and adapted slot of one neuron in an exported state
  replay_page_reference.py schedule RUN.h5 T
      every robot's pose at schedule step T, the step's samples, the groups, the geometry
      of each field (first_centre, cell_size, dims), and on each coordination field its
      robots' samples, the cells holding them and their first and last samples
      (/paths/<robot>/coordination_cells)
Prints one JSON object. With `serve`, reads such commands as JSON lists from stdin, one
a line, and answers each with one JSON line: one Python for a whole test run.
"""
import csv
import json
import os
import subprocess
import sys

import h5py
import numpy as np


def export(wenn, run, field, k, outdir):
    out = os.path.join(outdir, f"{field}-{k}.h5")
    table = os.path.join(outdir, f"{field}-{k}.csv")
    subprocess.run([wenn, "replay", run, "--field", field, "--cycle", str(k), "--export", out,
                    "--csv", table], check=True, stdout=subprocess.DEVNULL)
    with h5py.File(out, "r") as f:
        g = f[f"fields/{field}"]
        active = g["activation"][...] > 0
        occ = g["occupancy"][...] > 0
    with open(table) as t:
        rows = list(csv.DictReader(t))
    return active, occ, rows


def view(a, h, v, flip, fixed, block=1):
    """The page's pixels of array a: rows from the top, p = row * W + column."""
    index = tuple(slice(None) if i in (h, v) else fixed[i] for i in range(a.ndim))
    s = a[index]
    if a.ndim == 1:
        return s[None, ::block]
    if h > v:  # the slice's axes come in index order
        s = s.T
    img = s.T[::block, ::block]  # [v][h], the blocks' first neurons
    return img[::-1] if flip else img


def state(wenn, run, field, k, h, v, flip, fixed, outdir, block=1):
    active, occ, rows = export(wenn, run, field, k, outdir)
    before = export(wenn, run, field, k - 1, outdir)[0] if k > 0 else np.zeros_like(active)
    front = active & ~before
    A, F, O = (view(x, h, v, flip, fixed, block) for x in (active, front, occ))
    classes = np.full(A.shape, "r")
    classes[A] = "a"
    classes[F] = "f"
    classes[O] = "o"
    return {"W": int(A.shape[1]), "H": int(A.shape[0]), "classes": "".join(classes.ravel()),
            "active": int(rows[-1]["active"]) if rows else 0,
            "front": int(rows[-1]["size"]) if rows else 0, "rows": len(rows),
            "export": os.path.join(outdir, f"{field}-{k}.h5")}


def adapted_slot(stored, version):
    """The slot of an adapted_slot weight as stored (docs/RUN_FILE.md): -1 for none.
    Versions 1 and 2 store the slot, -1 for none; version 3 on store slot + 1, 0 for none."""
    if version >= 3:
        return stored - 1 if stored else -1
    return stored


def neuron(exported, field, coords):
    with h5py.File(exported, "r") as f:
        g = f[f"fields/{field}"]
        c = tuple(int(x) for x in coords.split(","))
        version = int(np.asarray(f.attrs["format_version"]).reshape(-1)[0])
        return {"activation": int(g["activation"][c]),
                "slot": adapted_slot(int(g["weights"][c]), version)}


def schedule(run, t):
    with h5py.File(run, "r") as f:
        poses = f["schedule"][t].tolist()
        samples = f["schedule_samples"][t].tolist() if "schedule_samples" in f else None
        robots = f["schedule"].attrs["robots"]
        robots = (robots.decode() if isinstance(robots, bytes) else str(robots)).split(",")
        fields = {n: {"first_centre": g.attrs["first_centre"].tolist(),
                      "cell_size": g.attrs["cell_size"].tolist(),
                      "dims": g.attrs["dims"].tolist()} for n, g in f["fields"].items()}
        robots = [r.strip() for r in robots]
        groups = f["schedule"].attrs.get("groups")
        groups = [] if groups is None else [
            g.split(",") for g in (groups.decode() if isinstance(groups, bytes) else str(groups)).split(";")]
        # Each coordination field at step t: its robots' samples and the cells holding them
        # (the row of /paths/<robot>/coordination_cells whose first..last sample range
        # contains the sample), and whether any of its cells spans several samples.
        coordination = {}
        for n, g in f["fields"].items():
            if not n.startswith("coordination"):
                continue
            axes = g.attrs["axes"]
            axes = (axes.decode() if isinstance(axes, bytes) else str(axes)).split(",")
            on = {"robots": axes, "samples": [], "cells": [], "spans": [], "stretched": False}
            for robot in axes:
                s = samples[robots.index(robot)]
                ds = f[f"paths/{robot}/coordination_cells"]
                named = ds.attrs["field"]
                assert (named.decode() if isinstance(named, bytes) else str(named)) == n, (robot, named)
                cells = ds[...]
                (hit,) = np.nonzero((cells[:, 0] <= s) & (s <= cells[:, 1]))
                assert len(hit) == 1, (robot, s)
                on["samples"].append(s)
                on["cells"].append(int(hit[0]))
                on["spans"].append([int(v) for v in cells[hit[0]]])
                on["stretched"] |= bool((cells[:, 1] > cells[:, 0]).any())
            coordination[n] = on
        return {"steps": int(f["schedule"].shape[0]), "poses": poses, "samples": samples,
                "robots": robots, "fields": fields, "groups": groups, "coordination": coordination}


def main(argv):
    if argv == ["serve"]:
        for line in sys.stdin:
            try:
                answer = command(json.loads(line))
            except Exception as e:  # the test prints it as the failure
                answer = {"error": f"{type(e).__name__}: {e}"}
            print(json.dumps(answer), flush=True)
        return
    r = command(argv)
    if r is None:
        sys.exit(__doc__)
    print(json.dumps(r))


def command(argv):
    if argv[:1] == ["state"] and len(argv) in (10, 11):
        wenn, run, field, k, h, v, flip, fixed, outdir = argv[1:10]
        r = state(wenn, run, field, int(k), int(h), int(v), flip == "1", json.loads(fixed), outdir,
                  int(argv[10]) if len(argv) == 11 else 1)
    elif argv[:1] == ["neuron"] and len(argv) == 4:
        r = neuron(*argv[1:])
    elif argv[:1] == ["schedule"] and len(argv) == 3:
        r = schedule(argv[1], int(argv[2]))
    else:
        return None
    return r


if __name__ == "__main__":
    main(sys.argv[1:])
