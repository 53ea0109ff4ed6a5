#!/usr/bin/env python3
"""Benchmark the Eq. 6 solvers over saved instances: Dolan-More performance profiles.

Instances are problem directories written by `pcofm detect --save-problems DIR`
(DIR/c1, DIR/c2), one DIR per shape, grouped in a root per basis size:

    for m in ../shared/data/tosca/*.off.xz; do
      pcofm detect $m --k 100 --save-problems instances/k100/$(basename $m .off.xz) --quiet
    done
    scripts/solver_profile.py --root instances/k100 --out profile/k100 --jobs 2

Each instance is solved by every solver (`pcofm compare-solvers DIR --trace`), all
from the instance's own start. Per instance, f* is the lowest final objective of
any solver. A solver solves the instance at the first time its trace reaches
f <= f* + tol |f*| (tol = --tolerance, 1e-6); if it never does (it stopped at a
limit, or in another local minimum), it fails it. The performance profile of a
solver is rho(tau) = the fraction of instances it solves within tau times the
fastest solver's time on that instance (Dolan & More 2002).

Writes OUT/reports/<shape>_<instance>.json (the compare-solvers reports; existing
ones are kept unless --force), OUT/profile.md (tables) and OUT/profile.png.
"""
import argparse
import concurrent.futures
import json
import math
import os
import statistics
import subprocess
import sys


def run_one(args, problem, report):
    cmd = [args.pcofm, "compare-solvers", problem, "--quiet", "--trace",
           "--solvers", args.solvers, "--report", report,
           "--set", f"solver.max_iterations={args.max_iterations}",
           "--set", f"solver.max_seconds={args.max_seconds}"]
    if args.repeat > 1:
        cmd += ["--repeat", str(args.repeat)]
    for s in args.set or []:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        return f"{problem}: exit {r.returncode}: {r.stderr.strip()}"
    return None


def time_to(trace, target):
    """First trace time with objective <= target, or None."""
    for t, f in zip(trace["seconds"], trace["objective"]):
        if f <= target:
            return t
    return None


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--root", required=True, help="directory of <shape>/c1, <shape>/c2")
    p.add_argument("--out", required=True)
    p.add_argument("--pcofm", default=os.path.join(os.path.dirname(__file__), "..", "build", "bin", "pcofm"))
    p.add_argument("--solvers", default="riemannian-trust-region,ceres-lbfgs,wen-yin")
    p.add_argument("--instances", default="c1,c2")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--max-iterations", type=int, default=20000)
    p.add_argument("--max-seconds", type=float, default=60)
    p.add_argument("--tolerance", type=float, default=1e-6)
    p.add_argument("--set", action="append", help="extra solver option NAME=VALUE")
    p.add_argument("--force", action="store_true")
    p.add_argument("--title", default="")
    args = p.parse_args()

    reports = os.path.join(args.out, "reports")
    os.makedirs(reports, exist_ok=True)
    todo = []
    for shape in sorted(os.listdir(args.root)):
        for inst in args.instances.split(","):
            problem = os.path.join(args.root, shape, inst)
            if not os.path.isfile(os.path.join(problem, "problem.json")):
                continue
            report = os.path.join(reports, f"{shape}_{inst}.json")
            todo.append((problem, report))
    run = [(pr, rep) for pr, rep in todo if args.force or not os.path.exists(rep)]
    print(f"{len(todo)} instances, {len(run)} to run", file=sys.stderr)
    errors = []
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        futures = {pool.submit(run_one, args, pr, rep): pr for pr, rep in run}
        for i, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            err = fut.result()
            if err:
                errors.append(err)
            print(f"\r{i}/{len(run)}", end="", file=sys.stderr)
    print(file=sys.stderr)
    for e in errors:
        print(e, file=sys.stderr)

    solvers = args.solvers.split(",")
    rows = []  # per instance: {solver: result}
    for _, rep in todo:
        if not os.path.exists(rep):
            continue
        with open(rep) as f:
            j = json.load(f)
        res = {s["name"]: s for s in j["solvers"] if s.get("objective") is not None}
        rows.append((os.path.basename(rep)[:-5], res))
    n = len(rows)
    if n == 0:
        sys.exit("no reports")

    times = {s: [] for s in solvers}  # time to solve, or None
    stats = {s: {"gap": [], "seconds": [], "iterations": [], "converged": 0, "grad8": 0,
                 "grad": []} for s in solvers}
    for name, res in rows:
        best = min(r["objective"] for r in res.values())
        target = best + args.tolerance * abs(best)
        for s in solvers:
            r = res.get(s)
            if r is None:
                times[s].append(None)
                continue
            st = stats[s]
            st["gap"].append((r["objective"] - best) / max(abs(best), 1e-300))
            st["seconds"].append(r["seconds"])
            st["iterations"].append(r["iterations"])
            st["converged"] += bool(r["converged"])
            g = r.get("gradient_norm")
            if g is not None:
                st["grad"].append(g)
                st["grad8"] += g <= 1e-8
            t = time_to(r["trace"], target) if "trace" in r else None
            if t is None and r["objective"] <= target:
                t = r["seconds"]
            times[s].append(t)

    taus = [1, 1.5, 2, 3, 5, 10, 20, 50, 100, 1000]
    ratios = {s: [] for s in solvers}
    for i in range(n):
        ts = [times[s][i] for s in solvers if times[s][i] is not None]
        fastest = min(ts) if ts else None
        for s in solvers:
            t = times[s][i]
            ratios[s].append(None if t is None or fastest is None else t / max(fastest, 1e-9))

    def profile(s, tau):
        return sum(1 for r in ratios[s] if r is not None and r <= tau) / n

    out = []
    title = args.title or os.path.basename(os.path.normpath(args.root))
    out.append(f"### {title}: {n} instances, tolerance {args.tolerance:g} on f\n")
    out.append("| solver | " + " | ".join(f"rho({t:g})" for t in taus) + " |")
    out.append("|---|" + "---:|" * len(taus))
    for s in solvers:
        out.append(f"| {s} | " + " | ".join(f"{profile(s, t):.2f}" for t in taus) + " |")
    out.append("")
    out.append("| solver | converged | gradient <= 1e-8 | median gap | max gap | "
               "median s | max s | median iterations |")
    out.append("|---|---:|---:|---:|---:|---:|---:|---:|")
    for s in solvers:
        st = stats[s]
        if not st["seconds"]:
            continue
        out.append(f"| {s} | {st['converged']}/{n} | {st['grad8']}/{n} | "
                   f"{statistics.median(st['gap']):.1e} | {max(st['gap']):.1e} | "
                   f"{statistics.median(st['seconds']):.3f} | {max(st['seconds']):.3f} | "
                   f"{statistics.median(st['iterations']):.0f} |")
    text = "\n".join(out) + "\n"
    with open(os.path.join(args.out, "profile.md"), "w") as f:
        f.write(text)
    print(text)

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no plot", file=sys.stderr)
        return
    grid = [10 ** (x / 50) for x in range(0, 151)]
    fig, ax = plt.subplots(figsize=(6, 4))
    for s in solvers:
        ax.step(grid, [profile(s, t) for t in grid], where="post", label=s)
    ax.set_xscale("log")
    ax.set_xlabel("tau (time / fastest solver's time)")
    ax.set_ylabel("fraction of instances solved")
    ax.set_ylim(0, 1.02)
    ax.set_title(f"{title}: {n} instances,\nsolved = f within {args.tolerance:g} of the best", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "profile.png"), dpi=120)


if __name__ == "__main__":
    main()
