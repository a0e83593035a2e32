#!/usr/bin/python3
"""The 4096 x 4096 run the replay page and `wenn_view.py animate` are timed on: a map
with 20 % of its pixels obstacles (seed 28), the goal in the top-left corner, run by the
event stepper: 155 MB, 8187 wavefronts, 13.4 M neurons active.

  make_run.py WENN_BINARY OUTDIR     writes OUTDIR/map4096.pgm and OUTDIR/run4096.h5
"""
import os
import subprocess
import sys

import numpy as np

if len(sys.argv) != 3:
    sys.exit(__doc__)
wenn, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
rng = np.random.default_rng(28)
img = np.where(rng.random((4096, 4096)) < 0.2, 0, 255).astype(np.uint8)
img[:8, :8] = 255  # the goal's corner free
pgm = os.path.join(out, "map4096.pgm")
with open(pgm, "wb") as f:
    f.write(b"P5\n4096 4096\n255\n" + img.tobytes())
subprocess.run([wenn, "simulate", "--map", pgm, "--goal", "2", "2", "--mode", "event",
                "--out", os.path.join(out, "run4096.h5")], check=True)
