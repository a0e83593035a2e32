#!/usr/bin/python3
"""wenn simulate over MPI ranks against one process (issue 30; bench/README.md, "Over MPI ranks").

    /usr/bin/python3 bench/mpi/run.py WENN FIELD_CASE --json OUT.json [--reps 3]
        [--tmp DIR] [--only GROUP,...] [--wait 150] [--reanalyse EARLIER.json]

WENN and FIELD_CASE are the MPI build's binaries (build-mpi/wenn,
build-mpi/tests/mpi/field_case). Every run is a whole process started by
`mpirun --allow-run-as-root --oversubscribe --bind-to none --tag-output -np K
/usr/bin/time -f 'maxrss_kb %M user_s %U sys_s %S' ...` (`-np 1` is the ordinary
one-process path, world size 1), timed by the wall clock from the start of mpirun to its
exit, in rounds whose order rotates; before each round it waits (--wait seconds at most)
for a second in which the CPUs are 90 % idle, and for each run it records the CPU time
other processes took meanwhile. `--bind-to none` because Open MPI binds one or two ranks
to a core each by default, which would put a 2-thread rank's threads on one core. Groups:

  event4096  4096 x 4096 PGM, 20 % obstacles (bench/whole_process/run.py's map), event:
             1 process x 1 and 2 threads, 2 and 3 ranks x 1 thread, and 1 thread
             without mpirun (the launcher's cost)
  sweep1024  1024 x 1024, 20 %, sweep: 1 process x 1 and 2 threads, 2 and 3 ranks x 1
  weak       the 4096 map's columns 2048-4095 (2048 x 4096, the goal on its first
             column) on 1 process x 1 thread, against event4096's 2 ranks
  field3d    field_case --dims 220,220,220 --k 2 --mode event --density 0.2: 1 process x
             1 and 2 threads, 2 ranks x 1; and the same at --density 1 (every neuron but
             the goal an obstacle: the process without the field's run, subtracted to
             estimate the run's own time, which field_case does not print)
  launcher   mpirun -np 1, 2, 3 /bin/true

From each run it keeps the wall time, `wenn simulate`'s "wall time X s field" and
updates, every rank's max RSS and (with -vv) every rank's debug line "rank R: rows [a, b),
C cycles, M halo messages, B halo bytes, X s halo, Y s agreeing". Then it reads the
1-process runs' wavefront logs (h5py) to model 16 and 64 ranks on a cluster for a 1e10
neuron field (the model's assumptions are in MODEL below and in the JSON). Prints a
summary and writes everything to OUT.json.
"""
import argparse
import datetime
import importlib.util
import json
import math
import os
import re
import resource
import shlex
import statistics
import subprocess
import sys
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

# The cluster the model assumes (not measured here).
MODEL = {
    "latency_s": 1.5e-6,
    "bandwidth_Bps": 10e9,
    "allgather": "log2(P) x latency",
    "halo": "latency + (bytes to both neighbours) / bandwidth: the two sends overlap",
    "ranks": [16, 64],
    "fields": {"2-D 1e5 x 1e5": [100000, 100000], "3-D 2154^3": [2154, 2154, 2154]},
}


def whole_process_make_map():
    spec = importlib.util.spec_from_file_location(
        "whole_process_run", os.path.join(HERE, "..", "whole_process", "run.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.make_map


def write_pgm(path, img):
    with open(path, "wb") as f:
        f.write(f"P5\n{img.shape[1]} {img.shape[0]}\n255\n".encode())
        f.write(np.ascontiguousarray(img).tobytes())


def read_pgm(path):
    with open(path, "rb") as f:
        data = f.read()
    head = data.split(maxsplit=4)
    w, h = int(head[1]), int(head[2])
    return np.frombuffer(data[len(data) - w * h:], dtype=np.uint8).reshape(h, w)


TIME_FORMAT = "maxrss_kb %M user_s %U sys_s %S"
RSS = re.compile(r"maxrss_kb (\d+) user_s ([\d.]+) sys_s ([\d.]+)")
TAG = re.compile(r"\[\d+,(\d+)\]<(stdout|stderr)>:")
DEBUG = re.compile(r"rank (\d+): rows \[(\d+), (\d+)\), (\d+) cycles, (\d+) halo messages, "
                   r"(\d+) halo bytes, ([\d.]+) s halo, ([\d.]+) s agreeing")


def cpu_busy_s():
    """Seconds of CPU time the whole machine has spent busy (every process, /proc/stat)."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    return (sum(v[:8]) - v[3] - v[4]) / os.sysconf("SC_CLK_TCK")


def children_cpu_s():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def wait_for_quiet(max_wait, need_idle=0.9):
    """Wait until the machine's CPUs were idle for need_idle of one second (others'
    builds and tests share these 2 cores), at most max_wait seconds; the idle share seen."""
    t_end = time.monotonic() + max_wait
    while True:
        b0, t0 = cpu_busy_s(), time.monotonic()
        time.sleep(1.0)
        idle = 1 - (cpu_busy_s() - b0) / ((time.monotonic() - t0) * os.cpu_count())
        if idle >= need_idle or time.monotonic() > t_end:
            return idle


def run_one(cmd, out):
    """One whole process: wall seconds, rank 0's stdout, per-rank RSS and debug lines, and
    the CPU time other processes took meanwhile (the machine's busy time less ours)."""
    if out and os.path.exists(out):
        os.remove(out)
    b0, c0 = cpu_busy_s(), children_cpu_s()
    t0 = time.perf_counter()
    done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    others = (cpu_busy_s() - b0) - (children_cpu_s() - c0)
    if done.returncode != 0:
        sys.stderr.write(done.stderr[-3000:])
        raise SystemExit(f"failed ({done.returncode}): {shlex.join(cmd)}")
    # --tag-output tags every piece a rank writes, not every line (/usr/bin/time writes
    # its line a character at a time), so the pieces are put together per rank first.
    streams = {}
    for text in (done.stdout, done.stderr):
        parts = TAG.split(text)
        if parts[0]:
            streams.setdefault((0, "plain"), []).append(parts[0])
        for i in range(1, len(parts), 3):
            streams.setdefault((int(parts[i]), parts[i + 1]), []).append(parts[i + 2])
    ranks = {}
    stdout = []
    for (rank, stream), pieces in streams.items():
        text = "".join(pieces)
        if rank == 0 and stream in ("stdout", "plain"):
            stdout += text.splitlines()
        if stream == "stdout":
            continue
        r = ranks.setdefault(rank, {"rank": rank})
        for d in DEBUG.finditer(text):
            r.update(rows=[int(d.group(2)), int(d.group(3))], cycles=int(d.group(4)),
                     messages=int(d.group(5)), bytes=int(d.group(6)),
                     halo_s=float(d.group(7)), agree_s=float(d.group(8)))
        t = RSS.search(text)
        if t:
            r.update(maxrss_kb=int(t.group(1)), user_s=float(t.group(2)),
                     sys_s=float(t.group(3)))
    res = {"wall_s": wall, "others_cpu_s": round(others, 3),
           "ranks": [ranks[k] for k in sorted(ranks)]}
    for line in stdout:
        if "wall time" in line:  # "  wall time    X s field, Y s with the run file"
            res["field_s"] = float(line.split()[2])
        elif line.strip().startswith("updates"):
            res["updates"] = int(line.split()[1])
        elif line.strip().startswith("cycles"):  # "N wavefronts; equilibrium in cycle C; A ..."
            w = line.split()
            res["wavefronts"], res["cycles"], res["active"] = int(w[1]), int(w[6][:-1]), int(w[7])
        elif line.strip().startswith("neurons"):
            res["free"] = int(line.split()[2].lstrip("("))
        elif line.strip().startswith("slabs"):
            res["slabs"] = line.split(None, 2)[2]
        elif "wavefronts" in line and "process" in line or "over" in line and "ranks" in line:
            res["wavefronts"] = int(line.split()[0])
    return res


def med(xs):
    return statistics.median(xs) if xs else float("nan")


def slab_bounds(free_per_row, parts):
    """Rows split so each slab's free neurons are as even as whole rows allow (a stand-in
    for partition_rows, for the model only: cut where the running sum passes p/P)."""
    c = np.concatenate([[0], np.cumsum(free_per_row)])
    cuts = np.searchsorted(c, c[-1] * np.arange(1, parts) / parts)
    return np.concatenate([[0], cuts, [len(free_per_row)]])


def wave_profile(h5, parts_list):
    """From a one-process run file's wavefront log: for P slabs along axis 0, the sum over
    cycles of the busiest slab's wavefront (what a cycle waits for), over the mean slab's
    (A / P), and the mean entries a slab sends its neighbours a cycle (its first and last
    row's wavefront neurons)."""
    with h5py.File(h5, "r") as f:
        g = f["fields/map"]
        dims = [int(d) for d in g.attrs["dims"]]
        occ = g["occupancy"][...].reshape(dims[0], -1)
        neurons = g["wavefronts/neurons"][...].astype(np.int64)
        offsets = g["wavefronts/offsets"][...]
    row = occ.shape[1]
    free_per_row = (occ == 0).sum(axis=1)
    cycle = np.repeat(np.arange(len(offsets) - 1), np.diff(offsets))
    rows = neurons // row
    out = {}
    for P in parts_list:
        b = slab_bounds(free_per_row, P)
        slab = np.searchsorted(b, rows, side="right") - 1
        counts = np.bincount(cycle * P + slab, minlength=(len(offsets) - 1) * P)
        counts = counts.reshape(-1, P)
        busiest = counts.max(axis=1).sum()
        edge = np.zeros(len(neurons), bool)
        for p in range(P):
            if p > 0:
                edge |= rows == b[p]
            if p + 1 < P:
                edge |= rows == b[p + 1] - 1
        e = np.bincount(cycle[edge] * P + slab[edge], minlength=(len(offsets) - 1) * P)
        e = e.reshape(-1, P)
        out[P] = {"imbalance": float(busiest / (len(neurons) / P)),
                  "edge_entries_per_cycle_busiest": float(e.max(axis=1).mean())}
    return {"dims": dims, "active": int(len(neurons)), "cycles": int(len(offsets) - 1),
            "parts": out}


def geometry_imbalance(dims, parts_list):
    """The same ratio as wave_profile's imbalance for an obstacle-free field of `dims`, the
    goal at its centre, P equal slabs, from the neighbourhood's graph distance alone (2-D
    order 1: |dx| + |dy|; 3-D order 2, steps of at most two nonzero coordinates:
    max(max |d|, ceil(sum |d| / 2))): at the model's own size, without obstacles."""
    L0, L1 = dims[0], dims[1]
    c0, c1 = L0 // 2, L1 // 2
    adx = np.abs(np.arange(L0) - c0)
    if len(dims) == 2:
        lo, hi = c1, L1 - 1 - c1
        maxd = int(adx.max()) + max(lo, hi) + 2
        out = {}
        for P in parts_list:
            b = np.linspace(0, L0, P + 1).round().astype(int)
            S = np.zeros((P, maxd + 2))
            for p in range(P):
                a = adx[b[p]:b[p + 1]]
                diff = np.zeros(maxd + 2)
                np.add.at(diff, a, 1)
                np.add.at(diff, a + 1, -1)
                np.add.at(diff, a + 1, 2)
                np.add.at(diff, a + lo + 1, -1); np.add.at(diff, a + hi + 1, -1)
                S[p] = np.cumsum(diff)
            out[P] = float(S.max(axis=0).sum() / (S.sum() / P))
        return out
    y = np.abs(np.arange(L1) - c1)
    my = np.maximum(y[:, None], y[None, :]).ravel()
    sy = (y[:, None] + y[None, :]).ravel()
    key, w = np.unique(my.astype(np.int64) * 1000000 + sy, return_counts=True)
    my, sy, w = key // 1000000, key % 1000000, w.astype(float)
    maxd = int(adx.max() + 2 * L1)
    H = {}
    for a in np.unique(adx):
        d = np.maximum(np.maximum(a, my), (a + sy + 1) // 2)
        H[int(a)] = np.bincount(d, weights=w, minlength=maxd + 1)
    out = {}
    for P in parts_list:
        b = np.linspace(0, L0, P + 1).round().astype(int)
        S = np.array([sum(H[int(a)] for a in adx[b[p]:b[p + 1]]) for p in range(P)])
        out[P] = float(S.max(axis=0).sum() / (S.sum() / P))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("wenn")
    ap.add_argument("field_case")
    ap.add_argument("--json", required=True)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--tmp", default="/tmp/wenn_bench_mpi")
    ap.add_argument("--only", default="")
    ap.add_argument("--wait", type=float, default=150,
                    help="before each round, wait up to this many seconds for idle CPUs")
    ap.add_argument("--reanalyse", default="",
                    help="an earlier OUT.json: its raw runs again, nothing run (the run files"
                         " in --tmp are read for the model)")
    a = ap.parse_args()
    os.makedirs(a.tmp, exist_ok=True)
    wenn, fc = os.path.abspath(a.wenn), os.path.abspath(a.field_case)

    make_map = whole_process_make_map()
    m4096 = os.path.join(a.tmp, "map4096_20.pgm")
    g4096 = make_map(m4096, 4096, 0.2)
    m1024 = os.path.join(a.tmp, "map1024_20.pgm")
    g1024 = make_map(m1024, 1024, 0.2)
    # The weak-scaling half: columns (axis 0) 2048-4095 of the 4096 map, so the goal
    # (2048, 2048) is on its column 0 and the farthest neuron about as far as in the whole.
    half = read_pgm(m4096)[:, 2048:]
    mhalf = os.path.join(a.tmp, "map2048x4096_20.pgm")
    write_pgm(mhalf, half)
    ghalf = (0, 2048)

    def mpirun(np_, cmd):
        return (["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none",
                 "--tag-output", "-np", str(np_), "/usr/bin/time", "-f", TIME_FORMAT] + cmd)

    def sim(pgm, goal, mode, threads, out):
        return [wenn, "simulate", "--map", pgm, "--goal", str(goal[0]), str(goal[1]), "--mode",
                mode, "--threads", str(threads), "--out", out, "-vv"]

    def case(density, threads, out):
        return [fc, "--dims", "220,220,220", "--k", "2", "--mode", "event", "--density",
                str(density), "--seed", "1", "--threads", str(threads), "--out", out]

    cmds = {}  # name -> (group, command, output file)
    for mode, pgm, goal, tag in (("event", m4096, g4096, "event4096"),
                                 ("sweep", m1024, g1024, "sweep1024")):
        for name, np_, t in (("p1t1", 1, 1), ("p1t2", 1, 2), ("r2t1", 2, 1), ("r3t1", 3, 1)):
            out = os.path.join(a.tmp, f"{tag}_{name}.h5")
            cmds[f"{tag}/{name}"] = (tag, mpirun(np_, sim(pgm, goal, mode, t, out)), out)
    out = os.path.join(a.tmp, "event4096_plain.h5")
    cmds["event4096/plain-t1"] = ("event4096", ["/usr/bin/time", "-f", TIME_FORMAT] +
                                  sim(m4096, g4096, "event", 1, out), out)
    out = os.path.join(a.tmp, "weak_p1t1.h5")
    cmds["weak/p1t1"] = ("weak", mpirun(1, sim(mhalf, ghalf, "event", 1, out)), out)
    for name, np_, t, d in (("p1t1", 1, 1, 0.2), ("p1t2", 1, 2, 0.2), ("r2t1", 2, 1, 0.2),
                            ("empty-p1t1", 1, 1, 1.0), ("empty-r2t1", 2, 1, 1.0)):
        out = os.path.join(a.tmp, f"field3d_{name}.h5")
        cmds[f"field3d/{name}"] = ("field3d", mpirun(np_, case(d, t, out)), out)
    for np_ in (1, 2, 3):
        cmds[f"launcher/np{np_}"] = ("launcher", mpirun(np_, ["/bin/true"]), None)
    if a.only:
        keep = a.only.split(",")
        cmds = {k: v for k, v in cmds.items() if v[0] in keep or k in keep}

    names = list(cmds)
    runs = {k: [] for k in names}
    load0 = os.getloadavg()
    started = datetime.datetime.now(datetime.timezone.utc)
    if a.reanalyse:
        with open(a.reanalyse) as f:
            old = json.load(f)
        runs = {k: v for k, v in old["raw"].items() if k in cmds}
        names = list(runs)
        a.reps = old["reps"]
        load0, load1 = old["load"], old["load"]
        load0, load1 = [load0[0]], [load1[1]]
        quiet_before = old.get("idle_before_rounds", [])
        started = datetime.datetime.fromisoformat(old["started"])
        ended = datetime.datetime.fromisoformat(old["ended"])
    quiet = quiet_before if a.reanalyse else []
    for r in range(0 if a.reanalyse else a.reps):
        quiet.append(round(wait_for_quiet(a.wait), 3))
        order = names[r % len(names):] + names[:r % len(names)]
        for k in order:
            _, cmd, out = cmds[k]
            runs[k].append(run_one(cmd, out))
        print(f"round {r + 1}/{a.reps} (idle {quiet[-1]:.0%} before): " +
              ", ".join(f"{k} {runs[k][-1]['wall_s']:.2f}" for k in names), flush=True)
    if not a.reanalyse:
        load1 = os.getloadavg()
        ended = datetime.datetime.now(datetime.timezone.utc)

    if not a.reanalyse:  # kept first, so that a failing analysis can be run again
        with open(a.json + ".raw", "w") as f:
            json.dump({"raw": runs, "reps": a.reps, "load": [load0[0], load1[0]],
                       "started": started.isoformat(), "ended": ended.isoformat()}, f)

    # Medians and the per-rank figures, per command.
    summary = {}
    for k in names:
        rs = runs[k]
        s = {"command": shlex.join(cmds[k][1]), "wall_s": med([x["wall_s"] for x in rs]),
             "wall_all_s": [round(x["wall_s"], 4) for x in rs],
             "others_cpu_all_s": [x.get("others_cpu_s") for x in rs]}
        for key in ("field_s", "updates", "cycles", "wavefronts", "active", "free", "slabs"):
            vals = [x[key] for x in rs if key in x]
            if vals:
                s[key] = med(vals) if key not in ("slabs",) else vals[0]
        if "field_s" in s:
            s["field_all_s"] = [x["field_s"] for x in rs if "field_s" in x]
        # The runs during which other processes took at most a tenth of a CPU for the
        # run's wall time: the machine's two cores are shared with others' builds.
        q = [x for x in rs if x.get("others_cpu_s", 0) <= 0.1 * x["wall_s"]]
        s["quiet_runs"] = len(q)
        if q:
            s["wall_quiet_s"] = med([x["wall_s"] for x in q])
            if all("field_s" in x for x in q):
                s["field_quiet_s"] = med([x["field_s"] for x in q])
        nr = len(rs[0]["ranks"])
        per_rank = []
        for i in range(nr):
            rk = [x["ranks"][i] for x in rs if i < len(x["ranks"])]
            pr = {"rank": rk[0]["rank"]}
            if all("maxrss_kb" in y for y in rk):
                for key in ("maxrss_kb", "user_s", "sys_s"):
                    pr[key] = med([y[key] for y in rk])
            if all("cycles" in y for y in rk):
                pr["rows"] = rk[0]["rows"]
                for key in ("cycles", "messages", "bytes", "halo_s", "agree_s"):
                    pr[key] = med([y[key] for y in rk])
            per_rank.append(pr)
        s["ranks"] = per_rank
        summary[k] = s

    derived = {}

    def get(k):
        return summary.get(k)

    # Communication per cycle, from the ranks' own counts, against compute per cycle.
    comm = {}
    for k in names:
        s = summary[k]
        if not any("cycles" in pr for pr in s["ranks"]):
            continue
        dims_row = 4096 if k.startswith(("event4096", "weak")) else 1024
        rows = []
        for pr in s["ranks"]:
            c = pr["cycles"]
            owned = (pr["rows"][1] - pr["rows"][0]) * dims_row
            rows.append({
                "rank": pr["rank"], "owned_neurons": owned,
                "messages_per_cycle": pr["messages"] / c,
                "bytes_per_cycle": pr["bytes"] / c,
                "entries_per_cycle": pr["bytes"] / c / 16,
                "halo_us_per_cycle": pr["halo_s"] / c * 1e6,
                "agree_us_per_cycle": pr["agree_s"] / c * 1e6,
                "field_us_per_cycle": s["field_s"] / c * 1e6,
                "compute_us_per_cycle": (s["field_s"] - pr["halo_s"] - pr["agree_s"]) / c * 1e6,
                "maxrss_kb": pr.get("maxrss_kb"),
                "rss_bytes_per_owned_neuron": pr.get("maxrss_kb", 0) * 1024 / owned,
            })
        comm[k] = rows
    derived["communication"] = comm

    # Memory: each rank's peak against the one process's.
    mem = {}
    for tag, n in (("event4096", 4096 * 4096), ("sweep1024", 1024 * 1024),
                   ("weak", 2048 * 4096)):
        for k in names:
            if k.startswith(tag + "/"):
                ks = [pr.get("maxrss_kb") for pr in summary[k]["ranks"]]
                mem[k] = {"maxrss_kb": ks, "bytes_per_neuron_whole": [x * 1024 / n for x in ks]}
    for k in names:
        if k.startswith("field3d/"):
            mem[k] = {"maxrss_kb": [pr.get("maxrss_kb") for pr in summary[k]["ranks"]]}
    # Each rank's peak against the neurons it owns, over the 2- and 3-rank runs of one map:
    # the slope is what a rank's memory grows by per owned neuron, the rest what it holds
    # whatever its slab (MPI, the program).
    for tag, row in (("event4096", 4096), ("sweep1024", 1024)):
        pts = [(((pr["rows"][1] - pr["rows"][0]) * row), pr["maxrss_kb"] * 1024)
               for k in (f"{tag}/r2t1", f"{tag}/r3t1") if k in summary
               for pr in summary[k]["ranks"] if "rows" in pr and "maxrss_kb" in pr]
        if len(pts) >= 3:
            x, y = np.array(pts, float).T
            slope, icpt = np.polyfit(x, y, 1)
            whole = row * row
            mem[f"fit_{tag}"] = {"points": pts, "bytes_per_owned": float(slope),
                                 "intercept_bytes": float(icpt),
                                 "fixed_bytes": float(icpt - whole)}
    derived["memory"] = mem

    # Speedups against 1 process x 1 thread, next to the 2-thread process's.
    sp = {}
    for tag in ("event4096", "sweep1024", "field3d"):
        base = get(f"{tag}/p1t1")
        if not base:
            continue
        row = {}
        for v in ("p1t2", "r2t1", "r3t1"):
            o = get(f"{tag}/{v}")
            if o:
                row[v] = {"wall": base["wall_s"] / o["wall_s"]}
                if "field_s" in o and "field_s" in base:
                    row[v]["field"] = base["field_s"] / o["field_s"]
        sp[tag] = row
    # field_case prints no field time: the run's share is estimated as the whole process
    # less the same process at density 1 (setup, file and exit alike, no wave).
    if get("field3d/p1t1") and get("field3d/empty-p1t1"):
        e1 = get("field3d/empty-p1t1")["wall_s"]
        est = {"p1t1": get("field3d/p1t1")["wall_s"] - e1}
        if get("field3d/p1t2"):
            est["p1t2"] = get("field3d/p1t2")["wall_s"] - e1
        if get("field3d/r2t1") and get("field3d/empty-r2t1"):
            est["r2t1"] = get("field3d/r2t1")["wall_s"] - get("field3d/empty-r2t1")["wall_s"]
        derived["field3d_run_estimate_s"] = est
        sp["field3d"]["estimated_run"] = {k: est["p1t1"] / v for k, v in est.items() if k != "p1t1"}
    if get("weak/p1t1") and get("event4096/r2t1"):
        w1, w2 = get("weak/p1t1"), get("event4096/r2t1")
        sp["weak"] = {"wall_1rank_half": w1["wall_s"], "wall_2rank_whole": w2["wall_s"],
                      "field_1rank_half": w1.get("field_s"), "field_2rank_whole": w2.get("field_s"),
                      "cycles": [w1.get("cycles"), w2.get("cycles")],
                      "efficiency_field": w1.get("field_s", 0) / w2.get("field_s", 1),
                      "efficiency_wall": w1["wall_s"] / w2["wall_s"]}
    derived["speedup"] = sp

    # The model: measured per-neuron cost and wave shape, assumed interconnect.
    model = {"assumed": MODEL, "cases": {}}
    lat, bw = MODEL["latency_s"], MODEL["bandwidth_Bps"]
    e1 = get("event4096/p1t1")
    if e1 and os.path.exists(cmds["event4096/p1t1"][2]):
        prof2 = wave_profile(cmds["event4096/p1t1"][2], [2, 16, 64])
        ns_active = e1["field_s"] / e1["active"] * 1e9
        ns_update = e1["field_s"] / e1["updates"] * 1e9
        model["measured_2d"] = {"ns_per_update": ns_update, "ns_per_active_neuron": ns_active,
                                "updates_per_active": e1["updates"] / e1["active"],
                                "active_fraction": e1["active"] / 4096 ** 2,
                                "cycles_per_side": e1["cycles"] / 4096, "profile": prof2}
        if get("event4096/r2t1"):
            pred = prof2["parts"][2]["imbalance"] * e1["active"] / 2 * ns_active * 1e-9
            model["check_2_ranks_2d"] = {
                "predicted_compute_s": pred,
                "measured_field_s": get("event4096/r2t1")["field_s"],
                "measured_compute_s_rank_max": max(
                    get("event4096/r2t1")["field_s"] - pr["halo_s"] - pr["agree_s"]
                    for pr in get("event4096/r2t1")["ranks"])}
    f1 = get("field3d/p1t1")
    prof3 = None
    if f1 and os.path.exists(cmds["field3d/p1t1"][2]):
        prof3 = wave_profile(cmds["field3d/p1t1"][2], [2, 16, 64])
        run_s = derived.get("field3d_run_estimate_s", {}).get("p1t1")
        model["measured_3d"] = {"run_estimate_s": run_s, "active": prof3["active"],
                                "ns_per_active_neuron": run_s / prof3["active"] * 1e9,
                                "active_fraction": prof3["active"] / 220 ** 3,
                                "cycles_per_side": prof3["cycles"] / 220, "profile": prof3}
    for label, dims in MODEL["fields"].items():
        meas = model.get("measured_2d" if len(dims) == 2 else "measured_3d")
        if not meas:
            continue
        side = dims[0]
        n = math.prod(dims)
        active = n * meas["active_fraction"]
        cycles = meas["cycles_per_side"] * side
        # Entries a slab sends a cycle: a 2-D wavefront crosses a row at a few points
        # whatever the side; a 3-D one crosses a plane along a curve as long as the side.
        scale = 1.0 if len(dims) == 2 else side / 220
        one = active * meas["ns_per_active_neuron"] * 1e-9
        rows = {"neurons": n, "active": active, "cycles": cycles,
                "one_thread_s": one, "per_rank": {}}
        geo = geometry_imbalance(dims, MODEL["ranks"])
        memfit = derived["memory"].get("fit_event4096")
        for P in MODEL["ranks"]:
            prof = meas["profile"]["parts"][P]
            entries = prof["edge_entries_per_cycle_busiest"] * scale
            halo_cycle = lat + entries * 16 / bw
            agree_cycle = math.log2(P) * lat
            row = {"imbalance_measured_log": prof["imbalance"], "imbalance_geometry": geo[P],
                   "halo_us_per_cycle": halo_cycle * 1e6, "agree_us_per_cycle": agree_cycle * 1e6,
                   "halo_bytes_per_cycle": entries * 16, "neurons_per_rank": n / P}
            for tag, f in (("log", prof["imbalance"]), ("geometry", geo[P])):
                compute = f * active / P * meas["ns_per_active_neuron"] * 1e-9
                total = compute + cycles * (halo_cycle + agree_cycle)
                row[f"compute_s_{tag}"] = compute
                row[f"compute_us_per_cycle_{tag}"] = compute / cycles * 1e6
                row[f"total_s_{tag}"] = total
                row[f"speedup_vs_one_thread_{tag}"] = one / total
            if memfit:
                # A rank of `wenn simulate` reads only its strip of the map
                # (maps::read_map_strip): what it holds grows with its owned neurons.
                row["rss_per_rank_GB"] = (memfit["fixed_bytes"] +
                                          memfit["bytes_per_owned"] * n / P) / 1e9
            rows["per_rank"][P] = row
        model["cases"][label] = rows
    derived["model"] = model

    result = {"started": started.isoformat(timespec="seconds"),
              "ended": ended.isoformat(timespec="seconds"),
              "load": [load0[0], load1[0]], "nproc": os.cpu_count(),
              "reps": a.reps, "idle_before_rounds": quiet, "runs": summary,
              "derived": derived, "raw": runs}
    try:
        result["commit"] = subprocess.run(["git", "-C", HERE, "rev-parse", "--short", "HEAD"],
                                          capture_output=True, text=True).stdout.strip()
    except OSError:
        pass
    os.makedirs(os.path.dirname(os.path.abspath(a.json)), exist_ok=True)
    with open(a.json, "w") as f:
        json.dump(result, f, indent=1, default=float)

    print(f"\n{a.reps} rounds, {started:%H:%M}-{ended:%H:%M} UTC, load {load0[0]:.2f} -> "
          f"{load1[0]:.2f}")
    for k in names:
        s = summary[k]
        extra = f", field {s['field_s']:.3f} s" if "field_s" in s else ""
        if s["quiet_runs"]:
            extra += f"; {s['quiet_runs']} quiet runs: wall {s['wall_quiet_s']:.3f} s"
            if "field_quiet_s" in s:
                extra += f", field {s['field_quiet_s']:.3f} s"
        rss = "/".join(f"{pr['maxrss_kb'] / 1024:.0f}" for pr in s["ranks"] if "maxrss_kb" in pr)
        print(f"  {k:22s} wall {s['wall_s']:.3f} s{extra}, max RSS {rss} MiB")
    for k, v in sp.items():
        print(f"  speedup {k}: {v}")
    for k, rows in comm.items():
        for r in rows:
            print(f"  {k} rank {r['rank']}: {r['messages_per_cycle']:.2f} msg/cycle, "
                  f"{r['bytes_per_cycle']:.1f} B/cycle, halo {r['halo_us_per_cycle']:.1f} us, "
                  f"agree {r['agree_us_per_cycle']:.1f} us, compute "
                  f"{r['compute_us_per_cycle']:.1f} us per cycle; "
                  f"{r['rss_bytes_per_owned_neuron']:.2f} B RSS per owned neuron")
    for k, v in mem.items():
        if k.startswith("fit_"):
            print(f"  memory {k}: {v['bytes_per_owned']:.2f} B per owned neuron + "
                  f"{v['intercept_bytes'] / 2**20:.0f} MiB")
    for label, rows in model["cases"].items():
        for P, m in rows["per_rank"].items():
            print(f"  model {label} P={P}: compute {m['compute_s_log']:.2f} s (imbalance "
                  f"{m['imbalance_measured_log']:.2f}; geometry {m['imbalance_geometry']:.2f}: "
                  f"{m['compute_s_geometry']:.2f} s), {rows['cycles']:.0f} cycles x (halo "
                  f"{m['halo_us_per_cycle']:.2f} + agree {m['agree_us_per_cycle']:.2f} us) = "
                  f"{m['total_s_log']:.2f} s ({m['total_s_geometry']:.2f}); one thread "
                  f"{rows['one_thread_s']:.0f} s; {m.get('rss_per_rank_GB', 0):.1f} GB a rank")
    return 0


if __name__ == "__main__":
    sys.exit(main())
