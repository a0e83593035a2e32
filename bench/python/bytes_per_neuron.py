"""Peak memory per neuron of wenn.simulate, which hands the whole wavefront log back:
    /usr/bin/python3 bench/python/bytes_per_neuron.py BUILD_DIR DIMS ORDER MODE [--out FILE]
DIMS as 215x215x215. The occupancy (20 % obstacles, seed 1, goal a free neuron in the
middle) is the caller's numpy array and exists before the mark; then the kernel's
peak-RSS mark is reset (/proc/self/clear_refs) and one line of JSON is printed: the peak
RSS growth over the neurons while wenn.simulate runs and returns its State."""
import json
import sys

import numpy as np


def status(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1]) * 1024
    return -1


def main():
    build, dims, order, mode = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
    out = sys.argv[sys.argv.index("--out") + 1] if "--out" in sys.argv else None
    sys.path.insert(0, f"{build}/python")
    import wenn

    shape = tuple(int(d) for d in dims.split("x"))
    rng = np.random.default_rng(1)
    occ = rng.random(shape) < 0.2
    goal = tuple(d // 2 for d in shape)
    occ[goal] = False
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")
    before = status("VmRSS")
    run = wenn.simulate(occ, goal, mode=mode, neighbourhood=order, threads=1, out=out)
    peak = status("VmHWM")
    n = occ.size
    print(json.dumps({"dims": dims, "neurons": n, "order": order, "mode": mode,
                      "out": out is not None, "wavefronts": run.cycles,
                      "neurons_dtype": str(run.neurons.dtype),
                      "bytes_per_neuron": round((peak - before) / n, 2)}))


if __name__ == "__main__":
    main()
