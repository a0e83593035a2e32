#!/usr/bin/python3
"""wenn's car-like paths against OMPL's sampling planners (README.md in this folder).

    run.py ompl   runs bench_carlike_ompl on every scenario, planner, budget and seed and
                  caches the runs in bench/results/carlike_vs_ompl/ompl.json (resuming:
                  runs already in the cache are kept; --fresh starts over)
    run.py wenn   runs `wenn plan SCENARIO --mode event` on every scenario and prints the
                  tables against the cached OMPL runs (seconds; for the converter's author)
    run.py all    both

    --clearance wenn  OMPL's states must keep the margin a wenn car path keeps along its
                  whole motion (bench_carlike_ompl --clearance wenn); its runs are cached in
                  ompl_clearance.json, and `run.py wenn --clearance wenn` compares with them

Scenarios: scenarios/case4.ws and the 20 of bench/carlike_vs_ompl/scenarios/ (generate.py).
"""

import argparse
import datetime
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
RESULTS = os.path.join(ROOT, "bench", "results", "carlike_vs_ompl")
CACHE = os.path.join(RESULTS, "ompl.json")
CLEARANCE_CACHE = os.path.join(RESULTS, "ompl_clearance.json")


def cache_of(args):
    return CLEARANCE_CACHE if args.clearance else CACHE

PLANNERS = [("rrtconnect", "RRTConnect + PathSimplifier"), ("rrtstar", "RRT*"),
            ("bitstar", "BIT*")]
BUDGETS = [1.0, 5.0]
SEEDS = [1, 2, 3, 4, 5]


def scenarios():
    random_dir = os.path.join(HERE, "scenarios")
    rand = sorted(os.path.join(random_dir, f) for f in os.listdir(random_dir) if f.endswith(".ws"))
    return [os.path.join(ROOT, "scenarios", "case4.ws")] + rand


def name(path):
    return os.path.splitext(os.path.basename(path))[0]


def machine():
    model = "unknown"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    return {"nproc": os.cpu_count(), "cpu": model, "kernel": platform.release(),
            "load_at_start": os.getloadavg()}


def write_json(path, data):
    # Written beside and renamed, so an interrupted run leaves the old cache whole.
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(data, f, indent=1)
        f.write("\n")
    os.replace(tmp, path)


def run_ompl(args):
    exe = os.path.join(args.build, "bench", "bench_carlike_ompl")
    if not os.access(exe, os.X_OK):
        sys.exit(f"run.py: expected {exe} (cmake --build {args.build} --target bench_carlike_ompl)")
    os.makedirs(RESULTS, exist_ok=True)
    cache = {"runs": []}
    path = cache_of(args)
    if os.path.exists(path) and not args.fresh:
        with open(path) as f:
            cache = json.load(f)
    cache.setdefault("machine", machine())
    cache.setdefault("started", datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"))
    cache["step"] = 0.02
    cache["clearance"] = args.clearance or 0
    done = {(r["scenario_name"], r["planner"], r["budget"], r["seed"]) for r in cache["runs"]}
    budgets = {p: BUDGETS for p, _ in PLANNERS}
    if args.rrtconnect_1s_only:
        budgets["rrtconnect"] = [1.0]
    for sc in scenarios():
        if args.only and name(sc) not in args.only:
            continue
        for planner, _ in PLANNERS:
            for budget in budgets[planner]:
                for seed in SEEDS:
                    key = (name(sc), planner, budget, seed)
                    if key in done:
                        continue
                    # One process per run: OMPL's seed is set before anything random exists.
                    cmd = [exe, os.path.relpath(sc, ROOT), "--planner", planner,
                           "--budget", f"{budget:g}", "--seed", str(seed)]
                    if args.clearance:
                        cmd += ["--clearance", args.clearance]
                    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
                    if out.returncode != 0:
                        sys.exit(f"run.py: {exe} on {sc} exited with {out.returncode}: "
                                 f"{out.stderr.strip()}")
                    rec = json.loads(out.stdout.strip().splitlines()[-1])
                    rec["scenario_name"] = name(sc)
                    rec["load"] = os.getloadavg()[0]
                    cache["runs"].append(rec)
                    done.add(key)
                    print(f"{name(sc):10s} {planner:10s} {budget:g} s seed {seed}: "
                          f"{'solved' if rec['solved'] else 'unsolved'} "
                          f"{rec['length']:.3f} first {rec['first_solution_s']:.3f} s"
                          f"{'  COLLIDES' if rec['colliding_samples'] else ''}", flush=True)
                    write_json(path, cache)
    cache["finished"] = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    write_json(path, cache)


# "  car    12 pieces, 40.1 world units before shortcutting; after 57 of 200 shortcuts:
#  9 pieces, 32.28 world units, 2 reversals; 0.021 s": the numbers after the last ':'.
CAR_LINE = re.compile(r"^\s*car\s+.*:\s*(\d+) pieces, ([0-9.eE+-]+) world units, (\d+) reversals?"
                      r"(?P<rest>.*?);\s*([0-9.eE+-]+) s\s*$")


def run_wenn_one(exe, sc, repeat=1):
    """One scenario: `repeat` runs (the same path each time, checked), the median times."""
    recs = [run_wenn_once(exe, sc) for _ in range(repeat)]
    rec = dict(recs[0])
    if any(r["length"] != rec["length"] or r.get("car_line", "").split(";")[0]
           != rec.get("car_line", "").split(";")[0] for r in recs):
        sys.exit(f"run.py: wenn plan {sc} gave different paths in {repeat} runs")
    for key in ("process_s", "conversion_s", "load"):
        if rec[key] is not None:
            rec[key] = med([r[key] for r in recs])
    rec["runs"] = repeat
    return rec


def run_wenn_once(exe, sc):
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.monotonic()
        out = subprocess.run([exe, "plan", sc, "--mode", "event", "--out",
                              os.path.join(tmp, "run.h5")], capture_output=True, text=True)
        wall = time.monotonic() - t0
    rec = {"scenario_name": name(sc), "exit": out.returncode, "process_s": wall,
           "found": False, "length": None, "conversion_s": None, "holonomic": False,
           "load": load}
    for line in out.stdout.splitlines():
        if re.match(r"^\s*path\s+\d+ configurations", line):
            rec["holonomic"] = True
        m = CAR_LINE.match(line)
        if m:
            rec.update(found=True, pieces=int(m.group(1)), length=float(m.group(2)),
                       reversals=int(m.group(3)), conversion_s=float(m.group(5)),
                       car_line=line.strip())
        elif re.match(r"^\s*(car|path)\s+none", line):
            rec["why"] = line.strip()
    if out.returncode not in (0, 3) and not rec["found"]:
        rec["stderr"] = out.stderr.strip()
    if out.returncode == 0 and not rec["found"]:
        sys.exit(f"run.py: wenn plan {sc} exited 0 but its summary has no car line this script "
                 f"reads (CAR_LINE in {__file__}):\n{out.stdout}")
    return rec


def med(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def fmt(x, digits=2):
    return "-" if x is None else f"{x:.{digits}f}"


def stats(runs):
    """Median length, best length and median first-solution time of solved runs."""
    ok = [r for r in runs if r["solved"]]
    return {"n": len(runs), "solved": len(ok), "median": med([r["length"] for r in ok]),
            "best": min((r["length"] for r in ok), default=None),
            "first": med([r["first_solution_s"] for r in ok])}


def tables(cache, wenn, only=None):
    by = {}
    for r in cache["runs"]:
        by.setdefault((r["scenario_name"], r["planner"], r["budget"]), []).append(r)
    names = [name(s) for s in scenarios() if not only or name(s) in only]
    rand = [n for n in names if n != "case4"]
    lines = []
    margin = max((r.get("clearance", 0) for r in cache["runs"]), default=0)
    if margin:
        lines.append(f"OMPL's states keep at least {margin:.6g} from every obstacle and the "
                     "border (`bench_carlike_ompl --clearance wenn`: what a wenn car path keeps "
                     "along its whole motion).")
        lines.append("")
    bad = [r for r in cache["runs"] if r["solved"] and (r["colliding_samples"] or not r["exact_ends"])]
    if bad:
        lines.append(f"**{len(bad)} OMPL paths fail our own check** (collision between samples "
                     "or inexact ends): " + ", ".join(
                         f"{r['scenario_name']} {r['planner']} {r['budget']:g} s seed {r['seed']}"
                         for r in bad))
        lines.append("")

    def rows(keyset, agg):
        out = ["| planner | budget | median length | best of 5 | first solution | solved |",
               "|---|---|---|---|---|---|"]
        for planner, label in PLANNERS:
            for budget in BUDGETS:
                per = [stats(by[(n, planner, budget)]) for n in keyset if (n, planner, budget) in by]
                if not per:
                    continue
                out.append(f"| {label} | {budget:g} s | {fmt(agg([p['median'] for p in per]))} | "
                           f"{fmt(agg([p['best'] for p in per]))} | "
                           f"{fmt(agg([p['first'] for p in per]), 3)} s | "
                           f"{sum(p['solved'] for p in per)} of {sum(p['n'] for p in per)} |")
        return out

    w = {r["scenario_name"]: r for r in wenn}
    lines.append("### Case 4")
    lines.append("")
    lines += rows(["case4"], med)
    c4 = w.get("case4")
    if c4:
        lines.append(f"| **wenn** (`plan --mode event`) | - | {fmt(c4['length'])} | - | "
                     f"conversion {fmt(c4['conversion_s'], 3)} s, process {fmt(c4['process_s'], 3)} s | "
                     f"{'yes' if c4['found'] else 'no'} |")
    lines.append("")
    lines.append(f"### The {len(rand)} random scenarios: the median over the scenarios of each "
                 "scenario's value (solved: runs in all)")
    lines.append("")
    lines += rows(rand, med)
    wl = [w[n]["length"] for n in rand if n in w and w[n]["found"]]
    wt = [w[n]["conversion_s"] for n in rand if n in w and w[n]["found"]]
    wp = [w[n]["process_s"] for n in rand if n in w]
    lines.append(f"| **wenn** (`plan --mode event`) | - | {fmt(med(wl))} | - | "
                 f"conversion {fmt(med(wt), 3)} s, process {fmt(med(wp), 3)} s | "
                 f"{len(wl)} of {len(rand)} |")
    both = [n for n in rand if n in w and w[n]["found"]]
    if both:
        lines.append("")
        lines.append(f"The same over the {len(both)} random scenarios where wenn has a certified "
                     "path:")
        lines.append("")
        lines += rows(both, med)
        lines.append(f"| **wenn** (`plan --mode event`) | - | {fmt(med(wl))} | - | "
                     f"conversion {fmt(med(wt), 3)} s | {len(wl)} of {len(both)} |")
    lines.append("")
    lines.append("### Per scenario: wenn against the best OMPL 5-s run (any planner, any seed)")
    lines.append("")
    lines.append("| scenario | wenn length | conversion | best 5-s OMPL (planner) | 5-s runs solved "
                 "| wenn / best | wenn certified where a 5-s OMPL run solved |")
    lines.append("|---|---|---|---|---|---|---|")
    ratios, covered, needed = [], 0, 0
    for n in names:
        five = [r for (s, p, b), rs in by.items() if s == n and b == 5.0 for r in rs]
        ok5 = [r for r in five if r["solved"]]
        best = min(ok5, key=lambda r: r["length"], default=None)
        wr = w.get(n)
        found = bool(wr and wr["found"])
        ratio = wr["length"] / best["length"] if found and best else None
        if n != "case4" and ratio is not None:
            ratios.append(ratio)
        if ok5:
            needed += 1
            covered += found
        cover = "-" if not ok5 else ("yes" if found else "**no**")
        wl_text = fmt(wr["length"], 4) if found else ("none" if wr else "not run")
        lines.append(f"| {n} | {wl_text} | {fmt(wr['conversion_s'], 3) + ' s' if found else '-'} | "
                     f"{fmt(best['length'], 4) + ' (' + best['planner'] + ')' if best else '-'} | "
                     f"{len(ok5)} of {len(five)} | {fmt(ratio, 5)} | {cover} |")
    lines.append("")
    lines.append(f"wenn certified a path in {covered} of the {needed} scenarios where a 5-s OMPL "
                 f"run solved; median wenn / best-5-s ratio over the random scenarios where both "
                 f"have a path: {fmt(med(ratios), 5)} ({len(ratios)} scenarios; wenn at or below "
                 f"the best in {sum(r <= 1 for r in ratios)} of them).")
    return "\n".join(lines)


def run_wenn(args):
    exe = os.path.join(args.build, "wenn")
    if not os.access(exe, os.X_OK):
        sys.exit(f"run.py: expected the wenn program in {args.build} (cmake --build {args.build} --target wenn)")
    path = cache_of(args)
    if args.save and os.path.realpath(args.save) in (os.path.realpath(CACHE),
                                                     os.path.realpath(CLEARANCE_CACHE)):
        sys.stderr.write(f"run.py: expected --save to name a file other than the OMPL caches it "
                         f"reads, got {args.save}\n")
        sys.exit(2)
    if not os.path.exists(path):
        sys.exit(f"run.py: expected the OMPL cache {path} (run.py ompl"
                 f"{' --clearance ' + args.clearance if args.clearance else ''})")
    with open(path) as f:
        cache = json.load(f)
    wenn = []
    for sc in scenarios():
        if args.only and name(sc) not in args.only:
            continue
        rec = run_wenn_one(exe, sc, args.repeat)
        wenn.append(rec)
        print(f"{rec['scenario_name']:10s} wenn: "
              + (f"{rec['length']:.3f} units, conversion {rec['conversion_s']:.3f} s"
                 if rec["found"] else f"no car path ({rec.get('why', 'exit ' + str(rec['exit']))})"),
              file=sys.stderr, flush=True)
    if args.save:
        write_json(args.save, {"date": datetime.datetime.now(datetime.timezone.utc)
                               .isoformat(timespec="seconds"), "machine": machine(),
                               "repeat": args.repeat, "runs": wenn})
    print(tables(cache, wenn, args.only))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["ompl", "wenn", "all"])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build folder (default build/)")
    ap.add_argument("--only", nargs="+", metavar="NAME", help="only these scenarios (e.g. case4 random03)")
    ap.add_argument("--fresh", action="store_true", help="ompl: start the cache over")
    ap.add_argument("--rrtconnect-1s-only", action="store_true", help="ompl: RRTConnect at 1 s only")
    ap.add_argument("--clearance", choices=["wenn"],
                    help="OMPL's states keep the margin wenn's car paths keep (separate cache)")
    ap.add_argument("--save", metavar="JSON", help="wenn: also write wenn's results here")
    ap.add_argument("--repeat", type=int, default=1, metavar="N",
                    help="wenn: run each scenario N times, times the median (default 1)")
    args = ap.parse_args()
    if args.what in ("ompl", "all"):
        run_ompl(args)
    if args.what in ("wenn", "all"):
        run_wenn(args)


if __name__ == "__main__":
    main()
