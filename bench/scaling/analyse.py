"""Analysis of one scaling study (bench/SCALING.md).

    /usr/bin/python3 bench/scaling/analyse.py OUT_DIR

OUT_DIR holds what run_scaling.sh wrote: scaling.csv (bench_scaling), memory.txt
(bench_memory and bench_scaling --memory lines), machine.txt. Writes OUT_DIR/scaling.png
(log-log time against N, one panel per dimension x density) and copies it to
bench/scaling.png; prints the summary as Markdown tables.
"""
import csv
import os
import re
import shutil
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DENSITIES = (0.0, 0.2, 0.35)
METHODS = (("event", 1), ("event", 2), ("sweep", 1), ("sweep", 2), ("bfs", 1))
TARGET_EVENT_OVER_BFS = 1.5
TARGET_SWEEP_UPDATES = 1e9
TARGET_WRITE_OVERHEAD = 10.0
TARGET_BYTES = 16.0


def load(out):
    with open(os.path.join(out, "scaling.csv")) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in ("N", "threads", "reps", "cycles", "updates", "active", "reachable"):
            r[k] = int(r[k])
        for k in ("density", "time_s", "min_s", "field_s", "extra"):
            r[k] = float(r[k])
    return rows


def series(rows, dim, method, threads, density):
    pts = sorted((r["N"], r["time_s"], r) for r in rows
                 if r["record"] == "run" and r["dim"] == dim and r["method"] == method
                 and r["threads"] == threads and abs(r["density"] - density) < 1e-9)
    return pts


def exponent(pts, nmin=1e4):
    """Least squares slope of log t against log N over N >= nmin."""
    sel = [(n, t) for n, t, _ in pts if n >= nmin and t > 0]
    if len(sel) < 2:
        return float("nan"), len(sel)
    x = np.log([n for n, _ in sel])
    y = np.log([t for _, t in sel])
    return float(np.polyfit(x, y, 1)[0]), len(sel)


def ceilings(rows):
    c = {}
    for r in rows:
        if r["record"] == "ceiling":
            c[(r["phase"], r["method"], r["threads"])] = r
    return c


def fmt_n(n):
    e = int(np.floor(np.log10(n)))
    m = n / 10 ** e
    if round(m, 1) >= 9.95:
        e, m = e + 1, m / 10
    return f"{m:.2g}e{e}" if abs(m - round(m)) > 0.05 else f"{round(m)}e{e}"


def plot(rows, out):
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5), sharex=False, sharey="row")
    style = {("event", 1): ("tab:blue", "-", "o"), ("event", 2): ("tab:blue", "--", "s"),
             ("sweep", 1): ("tab:red", "-", "o"), ("sweep", 2): ("tab:red", "--", "s"),
             ("bfs", 1): ("black", ":", "^")}
    for i, dim in enumerate(("2d", "3d")):
        for j, d in enumerate(DENSITIES):
            ax = axes[i][j]
            for m, t in METHODS:
                pts = series(rows, dim, m, t, d)
                if not pts:
                    continue
                col, ls, mk = style[(m, t)]
                k, _ = exponent(pts)
                ax.loglog([p[0] for p in pts], [p[1] for p in pts], color=col, ls=ls, marker=mk, ms=4,
                          label=f"{m} {t}t (N^{k:.2f})")
            stops = [r for r in rows if r["record"] == "stop" and r["dim"] == dim
                     and abs(r["density"] - d) < 1e-9]
            for r in stops:
                ax.axvline(r["N"], color="tab:red", alpha=0.25, lw=3)
            ax.set_title(f"{dim.upper()}, {int(round(d * 100))}% obstacles", fontsize=10)
            ax.grid(True, which="major", alpha=0.3)
            ax.legend(fontsize=7, loc="upper left")
            if j == 0:
                ax.set_ylabel("run time [s]")
            if i == 1:
                ax.set_xlabel("neurons N")
    fig.suptitle("WENN scaling: time against N (K=1; shaded: where the sweep series stopped)", fontsize=11)
    fig.tight_layout()
    png = os.path.join(out, "scaling.png")
    fig.savefig(png, dpi=72)
    plt.close(fig)
    # Only a full study replaces the committed plot; --quick (WENN_SCALING_QUICK=1)
    # keeps its picture in the output folder.
    if os.environ.get("WENN_SCALING_QUICK") == "1":
        return png, png
    dest = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scaling.png")
    shutil.copyfile(png, dest)
    return png, os.path.normpath(dest)


def read_memory(out):
    res = []
    path = os.path.join(out, "memory.txt")
    if not os.path.exists(path):
        return res
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) < 3:
                continue
            kv = dict(p.split("=", 1) for p in parts[2:] if "=" in p)
            res.append((parts[0], parts[1], kv))
    return res


def read_machine(out):
    m = {}
    path = os.path.join(out, "machine.txt")
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                k, _, v = line.rstrip("\n").partition(" ")
                m[k] = v
    return m


def main(out):
    rows = load(out)
    mach = read_machine(out)
    png, dest = plot(rows, out)
    p = print
    p("# Scaling study summary\n")
    for k in ("date_start", "date_end", "study_seconds", "nproc", "cpu", "mem_total_kB", "uptime_start",
              "uptime_end"):
        if k in mach:
            p(f"- {k}: {mach[k]}")
    p(f"- plot: {png} (copied to {dest}, {os.path.getsize(dest) // 1024} KB)\n")

    # Ceilings.
    c = ceilings(rows)
    p("## 2-thread ceilings (same total work on 1 and on 2 threads)\n")
    p("| probe | phase | 1 thread [s] | 2 threads [s] | speedup | GB/s 1t | GB/s 2t |")
    p("|---|---|---|---|---|---|---|")
    ceil_speed = {}
    for probe in ("compute", "stream"):
        for phase in ("start", "end"):
            a, b = c.get((phase, probe, 1)), c.get((phase, probe, 2))
            if not a or not b:
                continue
            s = a["time_s"] / b["time_s"]
            ceil_speed.setdefault(probe, []).append(s)
            g1 = f"{a['extra']:.1f}" if probe == "stream" else ""
            g2 = f"{b['extra']:.1f}" if probe == "stream" else ""
            p(f"| {probe} | {phase} | {a['time_s']:.4f} | {b['time_s']:.4f} | {s:.2f} | {g1} | {g2} |")
    stream_gbs = [c[k]["extra"] for k in c if k[1] == "stream"]
    p("")

    # Exponents.
    p("## Growth exponents (least squares of log t on log N, N >= 1e4)\n")
    p("| dim | density | method | threads | exponent | points | largest N | stopped before N |")
    p("|---|---|---|---|---|---|---|---|")
    for dim in ("2d", "3d"):
        for d in DENSITIES:
            for m, t in METHODS:
                pts = series(rows, dim, m, t, d)
                if not pts:
                    continue
                k, npts = exponent(pts)
                stop = [r for r in rows if r["record"] == "stop" and r["dim"] == dim and r["method"] == m
                        and r["threads"] == t and abs(r["density"] - d) < 1e-9]
                st = f"{fmt_n(stop[0]['N'])} (est. {stop[0]['extra']:.0f} s, {stop[0]['phase']})" if stop else "-"
                p(f"| {dim} | {int(round(d * 100))}% | {m} | {t} | {k:.2f} | {npts} | {fmt_n(pts[-1][0])} | {st} |")
    p("")

    # Strong scaling.
    p("## Strong scaling 1 -> 2 threads (t1 / t2)\n")
    cs = ceil_speed.get("compute", [])
    ss = ceil_speed.get("stream", [])
    p(f"Measured ceilings: compute {', '.join(f'{x:.2f}' for x in cs)}; "
      f"stream {', '.join(f'{x:.2f}' for x in ss)} (start, end).\n")
    p("| dim | density | N | event t1 [s] | event speedup | sweep t1 [s] | sweep speedup |")
    p("|---|---|---|---|---|---|---|")
    for dim in ("2d", "3d"):
        for d in DENSITIES:
            e1 = {n: t for n, t, _ in series(rows, dim, "event", 1, d)}
            e2 = {n: t for n, t, _ in series(rows, dim, "event", 2, d)}
            s1 = {n: t for n, t, _ in series(rows, dim, "sweep", 1, d)}
            s2 = {n: t for n, t, _ in series(rows, dim, "sweep", 2, d)}
            for n in sorted(e1):
                es = f"{e1[n] / e2[n]:.2f}" if n in e2 else "-"
                sw1 = f"{s1[n]:.4g}" if n in s1 else "-"
                sws = f"{s1[n] / s2[n]:.2f}" if n in s1 and n in s2 else "-"
                p(f"| {dim} | {int(round(d * 100))}% | {fmt_n(n)} | {e1[n]:.4g} | {es} | {sw1} | {sws} |")
    p("")

    # Event / BFS.
    p("## Event stepper over the plain BFS (1-thread BFS; event on 1 and 2 threads)\n")
    p("| dim | density | N | BFS [s] | BFS ns/neuron | event 1t [s] | event 1t ns/neuron | event 1t/BFS | event 2t [s] | event 2t/BFS |")
    p("|---|---|---|---|---|---|---|---|---|---|")
    ratio_target = None
    for dim in ("2d", "3d"):
        for d in DENSITIES:
            b = {n: t for n, t, _ in series(rows, dim, "bfs", 1, d)}
            e = {n: t for n, t, _ in series(rows, dim, "event", 1, d)}
            e2 = {n: t for n, t, _ in series(rows, dim, "event", 2, d)}
            for n in sorted(b):
                if n not in e or n < 1e4:
                    continue
                r = e[n] / b[n]
                t2 = f"{e2[n]:.4g}" if n in e2 else "-"
                r2 = f"{e2[n] / b[n]:.2f}" if n in e2 else "-"
                p(f"| {dim} | {int(round(d * 100))}% | {fmt_n(n)} | {b[n]:.4g} | {b[n] * 1e9 / n:.2f} | "
                  f"{e[n]:.4g} | {e[n] * 1e9 / n:.2f} | {r:.2f} | {t2} | {r2} |")
            if dim == "2d" and abs(d - 0.2) < 1e-9 and b:
                nmax = max(n for n in b if n in e)
                ratio_target = (nmax, e[nmax] / b[nmax],
                                e2[nmax] / b[nmax] if nmax in e2 else None)
    p("")

    # Sweep updates/s.
    p("## Sweep throughput (neuron updates per second)\n")
    p("| dim | density | N | cycles | 1 thread | 2 threads |")
    p("|---|---|---|---|---|---|")
    best_sweep = (0.0, None)
    for dim in ("2d", "3d"):
        for d in DENSITIES:
            s1 = {n: r for n, _, r in series(rows, dim, "sweep", 1, d)}
            s2 = {n: r for n, _, r in series(rows, dim, "sweep", 2, d)}
            for n in sorted(s1):
                if n < 1e4:
                    continue
                u1 = s1[n]["updates"] / s1[n]["time_s"]
                u2 = s2[n]["updates"] / s2[n]["time_s"] if n in s2 else float("nan")
                if dim == "2d":
                    for u, t in ((u1, 1), (u2, 2)):
                        if u == u and u > best_sweep[0]:
                            best_sweep = (u, (n, d, t))
                p(f"| {dim} | {int(round(d * 100))}% | {fmt_n(n)} | {s1[n]['cycles']} | {u1:.3g} | {u2:.3g} |")
    p("")

    # Write overhead.
    p("## Run file writing (event stepper, 1 thread)\n")
    p("| density | N | field only [s] | with run file [s] | finish+commit [s] | overhead |")
    p("|---|---|---|---|---|---|")
    worst_large = None
    at_largest = {}
    for d in DENSITIES:
        for r in sorted((r for r in rows if r["record"] == "write" and abs(r["density"] - d) < 1e-9),
                        key=lambda r: r["N"]):
            ov = (r["time_s"] / r["field_s"] - 1) * 100
            if r["N"] >= 1e6:
                worst_large = max(worst_large or -1e9, ov)
            if d not in at_largest or r["N"] > at_largest[d][0]:
                at_largest[d] = (r["N"], ov)
            p(f"| {int(round(d * 100))}% | {fmt_n(r['N'])} | {r['field_s']:.4g} | {r['time_s']:.4g} | "
              f"{r['extra']:.4g} | {ov:+.0f} % |")
    p("")

    # Memory.
    mem = read_memory(out)
    p("## Peak memory per neuron (fresh process, VmHWM - VmRSS before)\n")
    p("| tool | what | threads | N | density | bytes/neuron |")
    p("|---|---|---|---|---|---|")
    bytes_big = {}
    for tool, what, kv in mem:
        dens = kv.get("density", "0.30 (grid.hpp)")
        p(f"| {tool} | {what} | {kv.get('threads', '')} | {kv.get('N', '')} | {dens} | {kv.get('bytes_per_neuron', '')} |")
        if tool == "bench_scaling":
            bytes_big[(what, kv.get("threads"))] = float(kv["bytes_per_neuron"])
    p("")

    # Targets.
    p("## Targets\n")
    p("| target | measured | met |")
    p("|---|---|---|")
    if ratio_target:
        n, r, r2 = ratio_target
        for label, v in (("event 1t", r), ("event 2t", r2)):
            if v is None:
                continue
            p(f"| {label}/BFS <= {TARGET_EVENT_OVER_BFS} at 2-D 20% (largest N {fmt_n(n)}) | {v:.2f}x | "
              f"{'yes' if v <= TARGET_EVENT_OVER_BFS else 'no (%.1fx over)' % (v / TARGET_EVENT_OVER_BFS)} |")
    if best_sweep[1]:
        u, (n, d, t) = best_sweep
        p(f"| sweep >= 1e9 updates/s on 2-D K=1 (best: N {fmt_n(n)}, {int(round(d * 100))}%, {t}t) | {u:.3g}/s | "
          f"{'yes' if u >= TARGET_SWEEP_UPDATES else 'no (%.2fx short)' % (TARGET_SWEEP_UPDATES / u)} |")
    if worst_large is not None:
        p(f"| run file overhead <= {TARGET_WRITE_OVERHEAD:.0f}% (worst at N >= 1e6) | {worst_large:+.0f} % | "
          f"{'yes' if worst_large <= TARGET_WRITE_OVERHEAD else 'no'} |")
    for d, (n, ov) in sorted(at_largest.items()):
        p(f"| run file overhead <= {TARGET_WRITE_OVERHEAD:.0f}% at N {fmt_n(n)}, {int(round(d * 100))}% | {ov:+.0f} % | "
          f"{'yes' if ov <= TARGET_WRITE_OVERHEAD else 'no'} |")
    for (what, t), b in sorted(bytes_big.items()):
        if what in ("event", "sweep"):
            p(f"| {what} {t}t <= {TARGET_BYTES:.0f} B/neuron (2-D, largest N) | {b:.2f} B | "
              f"{'yes' if b <= TARGET_BYTES else 'no'} |")
    if stream_gbs:
        p(f"\nStream probe: {min(stream_gbs):.1f}-{max(stream_gbs):.1f} GB/s over the four measurements.")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
