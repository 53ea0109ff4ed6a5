#!/usr/bin/env python3
"""Side-by-side timing of solver variants over saved Eq. 6 instances.

Each variant is LABEL,PCOFM_BINARY[,NAME=VALUE...] (the --set options of
`pcofm compare-solvers`). Every instance (ROOT/<shape>/c1 and c2, written by
`pcofm detect --save-problems`) is solved by every variant in turn, one job, with
--repeat (3) inside each run, so the variants' times are measured side by side:

    scripts/solver_ab.py --root instances/k100 --out ab \\
        diag,build/bin/pcofm,solver.trust_region.preconditioner=eigenbasis-diagonal \\
        block,build/bin/pcofm

Prints one line per instance, then per variant the median / 90% / max seconds, the
converged count and the median Hessian products, and per variant against the first
the median time ratio and how many final objectives agree to 1e-9. Writes
OUT/rows.json.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--root", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--solver", default="riemannian-trust-region")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("variants", nargs="+", help="LABEL,BINARY[,NAME=VALUE...]")
    args = p.parse_args()
    variants = []
    for spec in args.variants:
        label, binary, *sets = spec.split(",")
        variants.append((label, binary, sets))
    os.makedirs(args.out, exist_ok=True)
    keys = ("seconds", "objective", "converged", "gradient_norm", "iterations",
            "hessian_products")
    rows = []
    for shape in sorted(os.listdir(args.root)):
        for inst in ("c1", "c2"):
            d = os.path.join(args.root, shape, inst)
            if not os.path.isdir(d):
                continue
            row = {"instance": f"{shape}/{inst}"}
            for label, binary, sets in variants:
                report = os.path.join(args.out, f"{shape}_{inst}_{label}.json")
                cmd = [binary, "compare-solvers", d, "--quiet", "--solvers", args.solver,
                       "--repeat", str(args.repeat), "--report", report]
                for s in sets:
                    cmd += ["--set", s]
                r = subprocess.run(cmd, capture_output=True, text=True)
                if r.returncode != 0:
                    sys.exit(f"{d}: {label}: exit {r.returncode}: {r.stderr.strip()}")
                s = json.load(open(report))["solvers"][0]
                row[label] = {k: s[k] for k in keys}
            rows.append(row)
            print(row["instance"], " ".join(
                f"{l} {row[l]['seconds']:.3f} {row[l]['hessian_products']}"
                for l, _, _ in variants), flush=True)
    if not rows:
        sys.exit(f"{args.root}: no <shape>/c1 or c2 instances")
    json.dump(rows, open(os.path.join(args.out, "rows.json"), "w"), indent=1)
    for l, _, _ in variants:
        sec = sorted(r[l]["seconds"] for r in rows)
        print(f"{l}: {len(rows)} instances, median {statistics.median(sec):.4f} s, "
              f"90% {sec[math.ceil(0.9 * len(sec)) - 1]:.4f}, max {sec[-1]:.4f}, converged "
              f"{sum(r[l]['converged'] for r in rows)}, gradient <= 1e-8 "
              f"{sum(r[l]['gradient_norm'] <= 1e-8 for r in rows)}, median Hessian products "
              f"{statistics.median(r[l]['hessian_products'] for r in rows)}")
    first = variants[0][0]
    for l, _, _ in variants[1:]:
        ratios = [r[l]["seconds"] / r[first]["seconds"] for r in rows]
        same = sum(abs(r[l]["objective"] - r[first]["objective"])
                   <= 1e-9 * abs(r[first]["objective"]) for r in rows)
        print(f"{l} / {first}: median time ratio {statistics.median(ratios):.3f} "
              f"({min(ratios):.3f}-{max(ratios):.3f}), same objective {same}/{len(rows)}")


if __name__ == "__main__":
    main()
