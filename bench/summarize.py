#!/usr/bin/env python3
"""Markdown summary of one bench_field run (the JSON of --benchmark_out, aggregates only).

    python3 bench/summarize.py build-bench/bench_field.json

Medians of the repetitions; "real" is wall-clock time (UseRealTime), "cpu" the calling
thread's CPU time (for single-threaded benchmarks it is robust against other processes
taking the core; for threaded ones it is not the whole cost, only the caller's share).
"""
import json
import sys


def main(path):
    with open(path) as f:
        data = json.load(f)
    med = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") == "median":
            med[b["run_name"]] = b

    def get(name, key="real_time"):
        return med[name][key]

    ev1, ev2 = "BM_event/threads:1/real_time", "BM_event/threads:2/real_time"
    sw1, sw2 = "BM_sweep/threads:1/real_time", "BM_sweep/threads:2/real_time"
    c1, c2 = "BM_ceiling_compute/threads:1/real_time", "BM_ceiling_compute/threads:2/real_time"
    s1, s2 = "BM_ceiling_stream/threads:1/real_time", "BM_ceiling_stream/threads:2/real_time"
    bfs, mc = "BM_bfs/real_time", "BM_map_cspace/real_time"

    ctx = data["context"]
    print(f"run {ctx['date']}, load average at start {ctx.get('load_avg')}")
    print()
    print("| quantity | median |")
    print("|---|---|")
    row = lambda k, v: print(f"| {k} | {v} |")
    row("BFS, ns/neuron (N = 1048576) [ns/reachable]",
        f"{get(bfs, 'ns_per_neuron'):.1f} [{get(bfs, 'ns_per_reachable'):.1f}]")
    for name, t in ((ev1, 1), (ev2, 2)):
        row(f"event {t} thr, ns/neuron [ns/reachable] [ns/update]",
            f"{get(name, 'ns_per_neuron'):.1f} [{get(name, 'ns_per_reachable'):.1f}] [{get(name, 'ns_per_update'):.1f}]")
    row("event updates per run, cycles", f"{get(ev1, 'updates'):.0f}, {get(ev1, 'cycles'):.0f}")
    row("map_cspace, ms (share of event 1 thr)", f"{get(mc):.3f} ({get(mc) / get(ev1):.1%})")
    row("**event 1 thr / BFS** (real) [cpu]",
        f"**{get(ev1) / get(bfs):.2f}x** [{get(ev1, 'cpu_time') / get(bfs, 'cpu_time'):.2f}x]")
    for name, t in ((sw1, 1), (sw2, 2)):
        row(f"sweep {t} thr, ns/neuron-update [updates/s]",
            f"{get(name, 'ns_per_update'):.2f} [{get(name, 'updates_per_s') / 1e6:.1f} M/s]")
    row("sweep per run: s, updates, cycles",
        f"{get(sw1) / 1e3:.2f} s / {get(sw2) / 1e3:.2f} s, {get(sw1, 'updates'):.0f}, {get(sw1, 'cycles'):.0f}")
    row("compute ceiling, 1 thr / 2 thr, ms", f"{get(c1):.1f} / {get(c2):.1f}")
    row("stream ceiling, 1 thr / 2 thr, GB/s", f"{get(s1, 'GB_per_s'):.1f} / {get(s2, 'GB_per_s'):.1f}")
    sp_c, sp_s = get(c1) / get(c2), get(s1) / get(s2)
    sp_sw, sp_ev = get(sw1) / get(sw2), get(ev1) / get(ev2)
    row("**2-thread ceiling, compute** [stream]", f"**{sp_c:.2f}x** [{sp_s:.2f}x]")
    row("**sweep 1->2 thread speedup**", f"**{sp_sw:.2f}x**")
    row("**sweep speedup / compute ceiling** [/ 2.0] [/ stream ceiling]",
        f"**{sp_sw / sp_c:.0%}** [{sp_sw / 2:.0%}] [{sp_sw / sp_s:.0%}]")
    row("event 1->2 thread speedup", f"{sp_ev:.2f}x")
    ps, pe = "BM_paired_sweep_vs_ceiling/real_time", "BM_paired_event_vs_bfs/real_time"
    if ps in med and pe in med:
        row("paired: event 1 thr / BFS [ns/neuron event, BFS]",
            f"{get(pe, 'event_over_bfs'):.2f}x [{get(pe, 'event_ns_per_neuron'):.1f}, {get(pe, 'bfs_ns_per_neuron'):.1f}]")
        row("paired: sweep ns/update 1 thr, 2 thr",
            f"{get(ps, 'sweep_ns_per_update_1t'):.2f}, {get(ps, 'sweep_ns_per_update_2t'):.2f}")
        row("paired: sweep speedup, compute ceiling",
            f"{get(ps, 'sweep_speedup'):.2f}x, {get(ps, 'ceiling_speedup'):.2f}x")
        row("**paired: sweep speedup / compute ceiling**", f"**{get(ps, 'fraction_of_ceiling'):.0%}**")
    print()
    cv = {b["run_name"]: b["real_time"] for b in data["benchmarks"] if b.get("aggregate_name") == "cv"}
    print("coefficient of variation of real time: " + ", ".join(
        f"{k.replace('/real_time', '')} {v:.0%}" for k, v in sorted(cv.items())))


if __name__ == "__main__":
    main(sys.argv[1])
