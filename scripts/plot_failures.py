#!/usr/bin/env python3
"""Pictures of where a method fails, from a `pcofm bench` results directory.

    /usr/bin/python3 scripts/plot_failures.py DIR --data-dir DATA [--method ours]
        [--count 4] [--out docs/img/failures.png]

For the `count` shapes with the lowest correspondence rate, draws the mesh
vertices (grey, subsampled) and the ground-truth points u coloured by their
geodesic error d(T(u), u') / eps: green below 1 (correct), red above. Three
views per shape would be nicer; one oblique view keeps the figure small.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from off_file import read_off  # noqa: E402


def largest_component(nv, faces):
    """Vertices of the largest edge-connected component, in file order."""
    parent = list(range(nv))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for a, b, c in faces:
        for u, w in ((a, b), (b, c)):
            ru, rw = find(u), find(w)
            if ru != rw:
                parent[ru] = rw
    used = sorted({v for f in faces for v in f})
    roots = {}
    for v in used:
        roots.setdefault(find(v), []).append(v)
    return np.array(max(roots.values(), key=len))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--data-dir", default=os.environ.get("PCOFM_DATA_DIR", "../shared/data"))
    ap.add_argument("--method", default="ours")
    ap.add_argument("--count", type=int, default=4)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    with open(os.path.join(a.dir, "results.json")) as f:
        res = json.load(f)
    gt = "symmetry" if "ground truth u" in res.get("title", "") else "kim"
    shapes = [s for s in res["shapes"] if a.method in s["methods"]]
    shapes.sort(key=lambda s: s["methods"][a.method].get("rate", 0))
    shapes = shapes[:a.count]
    fig = plt.figure(figsize=(3.2 * len(shapes), 3.6), dpi=110)
    for k, s in enumerate(shapes):
        dataset = "scape" if s["class"] == "scape" else "tosca"
        mesh = os.path.join(a.data_dir, dataset, s["name"] + ".off.xz")
        verts, faces = read_off(mesh)
        V = np.array(verts, dtype=float)
        pairs_path = (os.path.join(a.data_dir, "scape", "kim.pairs") if dataset == "scape" else
                      os.path.join(a.data_dir, "tosca", gt, s["class"] + ".pairs"))
        pairs = np.loadtxt(pairs_path, dtype=int).reshape(-1, 2)
        if s.get("gt_numbering") == "component":  # see docs/benchmark.md
            pairs = largest_component(len(verts), faces)[pairs]
        err = np.asarray(s["methods"][a.method]["errors"], dtype=float)
        ax = fig.add_subplot(1, len(shapes), k + 1, projection="3d")
        sub = V[::max(1, len(V) // 3000)]
        ax.scatter(sub[:, 0], sub[:, 1], sub[:, 2], s=0.3, c="0.8", depthshade=False)
        P = V[pairs[:len(err), 0]]
        ok = err < 1.0
        ax.scatter(P[ok, 0], P[ok, 1], P[ok, 2], s=6, c="tab:green", depthshade=False)
        ax.scatter(P[~ok, 0], P[~ok, 1], P[~ok, 2], s=9, c="tab:red", depthshade=False)
        rng = (V.max(0) - V.min(0)).max() / 2
        mid = (V.max(0) + V.min(0)) / 2
        for setlim, m in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), mid):
            setlim(m - rng, m + rng)
        ax.set_axis_off()
        ax.set_title(f"{s['name']}: {100 * s['methods'][a.method]['rate']:.1f}%", fontsize=9)
    fig.suptitle(f"{a.method}: ground-truth points u, green if d(T(u), u') < eps, red otherwise",
                 fontsize=9)
    fig.tight_layout()
    out = a.out or os.path.join(a.dir, "failures.png")
    fig.savefig(out)
    print(out)


if __name__ == "__main__":
    main()
