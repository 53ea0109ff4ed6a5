#!/usr/bin/env python3
"""Cumulative geodesic-error curves from a `pcofm bench` results directory.

    /usr/bin/python3 scripts/plot_bench.py DIR [--out FILE.png] [--max-error 2]

Reads DIR/results.json and draws, for every method, the fraction of ground-truth
points whose geodesic error is below x (x in units of eps = sqrt(area/(20 pi))),
over all shapes; the vertical line at x = 1 is the correspondence-rate threshold.
Also writes one figure per class (DIR/curves_<class>.png).
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def short_name(method):
    """A legend label: the solver override of make_results.py's LIMITED method by name,
    other long override lists cut."""
    if method.startswith("ours+solver.name=ceres-lbfgs+solver.max_iterations=300"):
        return "ours, lbfgs-300"
    return method if len(method) <= 40 else method[:37] + "..."


def curves(shapes, methods, max_error):
    xs = np.linspace(0.0, max_error, 401)
    out = {}
    for m in methods:
        errs = []
        for s in shapes:
            r = s["methods"].get(m)
            if r is None:
                continue
            e = r.get("errors") or []
            if not e:  # a failed run: every point is a miss
                e = [1e3] * int(s.get("num_pairs", 0) or 0)
            errs.extend(e)
        if errs:
            errs = np.sort(np.asarray(errs))
            out[m] = (xs, np.searchsorted(errs, xs, side="left") / len(errs))
    return out


def draw(path, title, data):
    fig, ax = plt.subplots(figsize=(5.5, 4.0), dpi=120)
    for m, (xs, ys) in data.items():
        ax.plot(xs, ys, label=f"{short_name(m)} ({ys[np.searchsorted(xs, 1.0)]:.3f} at 1)")
    ax.axvline(1.0, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("geodesic error / eps")
    ax.set_ylabel("fraction of ground-truth points")
    ax.set_ylim(0, 1.01)
    ax.set_xlim(xs[0], xs[-1])
    ax.grid(alpha=0.3)
    ax.set_title(title)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--out", default=None)
    ap.add_argument("--max-error", type=float, default=2.0)
    ap.add_argument("--no-classes", action="store_true")
    a = ap.parse_args()
    path = os.path.join(a.dir, "results.json")
    try:
        with open(path) as f:
            res = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"plot_bench.py: {path}: {e}")
    shapes, methods = res["shapes"], res["methods"]
    out = a.out or os.path.join(a.dir, "curves.png")
    draw(out, res.get("title", "pcofm bench"), curves(shapes, methods, a.max_error))
    print(out)
    if not a.no_classes:
        for cls in sorted({s["class"] for s in shapes}):
            sub = [s for s in shapes if s["class"] == cls]
            p = os.path.join(a.dir, f"curves_{cls}.png")
            draw(p, f"{cls} ({len(sub)} shapes)", curves(sub, methods, a.max_error))
            print(p)


if __name__ == "__main__":
    main()
