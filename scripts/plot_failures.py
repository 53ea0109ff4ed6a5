#!/usr/bin/env python3
"""Pictures of where a method fails, from a `pcofm bench` results directory.

    /usr/bin/python3 scripts/plot_failures.py DIR --data-dir DATA [--method ours]
        [--count 4] [--out docs/img/failures.png]

For the `count` shapes with the lowest correspondence rate, draws the shaded mesh
(pcofm.render, from --python DIR, default build/python) with a small disk around
every ground-truth point u coloured by its geodesic error d(T(u), u') / eps: green
below 1 (correct), red above. Without the module it falls back to a point scatter.
One oblique view per shape keeps the figure small.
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
    ap.add_argument("--python", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                     "..", "build", "python"),
                    help="where the pcofm module is (for the shaded meshes)")
    a = ap.parse_args()
    sys.path.insert(0, a.python)
    try:
        import pcofm.render as render
    except ImportError:
        render = None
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
        P = V[pairs[:len(err), 0]]
        ok = err < 1.0
        if render is not None:
            F = np.array(faces, dtype=np.int64)
            d = V[F[:, 1]] - V[F[:, 0]]
            e = V[F[:, 2]] - V[F[:, 0]]
            area = 0.5 * np.linalg.norm(np.cross(d, e), axis=1).sum()
            radius = 0.15 * np.sqrt(area / (20 * np.pi))  # 0.15 eps
            colors = np.full((len(V), 3), 0.82)
            for p, good in zip(P, ok):
                near = np.linalg.norm(V - p, axis=1) < radius
                colors[near] = (0.1, 0.65, 0.2) if good else (0.85, 0.1, 0.1)
            ax = fig.add_subplot(1, len(shapes), k + 1)
            # TOSCA and SCAPE are z-up: view from the side, slightly above.
            Vy = V[:, [0, 2, 1]] * np.array([1, 1, -1])
            render.draw(ax, Vy, F, colors, view=(20.0, 35.0), aspect=3.2 / 3.2)
        else:
            ax = fig.add_subplot(1, len(shapes), k + 1, projection="3d")
            sub = V[::max(1, len(V) // 3000)]
            ax.scatter(sub[:, 0], sub[:, 1], sub[:, 2], s=0.3, c="0.8", depthshade=False)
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
