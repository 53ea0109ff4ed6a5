#!/usr/bin/env python3
"""Worked example of docs/python.md: load a mesh, detect its intrinsic
symmetry, colour the vertices by the map, plot with matplotlib.

    PYTHONPATH=build/python python3 python/examples/detect_and_plot.py [--mesh M.off] [--out P.png]

Without --mesh it makes a bent demo animal (pcofm.make_shape), whose true
symmetry is known, writes it to a temporary OFF file and loads that. Exits 1
if the symmetry found is not reliable (or, on the demo shape, not the true
one), so it doubles as a test (ctest python.example_detect_and_plot).
"""
import argparse
import os
import sys
import tempfile

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

import pcofm


def plot_mesh(ax, V, F, vertex_colors, title, elev, azim):
    """A coloured triangle mesh on a 3-D axis (face colour = mean of its corners).
    The demo shapes are y-up; matplotlib's 3-D axes are z-up, hence (z, x, y)."""
    V = V[:, [2, 0, 1]]
    faces = Poly3DCollection(V[F], facecolors=vertex_colors[F].mean(axis=1), linewidths=0)
    ax.add_collection3d(faces)
    lo, hi = V.min(axis=0), V.max(axis=0)
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2
    for set_lim, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        set_lim(c - half, c + half)
    ax.view_init(elev=elev, azim=azim)
    ax.set_axis_off()
    ax.set_title(title)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mesh", help="a mesh file (default: a generated bent animal)")
    parser.add_argument("--out", default="detect_and_plot.png", help="the figure to write")
    args = parser.parse_args()

    truth = None
    with tempfile.TemporaryDirectory() as tmp:
        path = args.mesh
        if path is None:
            shape = pcofm.make_shape("animal", target_vertices=2000,
                                     bends=[("front_left_leg", 0.5), ("tail", 0.6)])
            path = os.path.join(tmp, "animal.off")
            pcofm.save_mesh(path, shape["V"], shape["F"])
            truth = shape["symmetry"]
        # 1. Load: V float64 #V x 3, F int32 #F x 3.
        V, F = pcofm.load_mesh(path)
    print(f"{path}: {len(V)} vertices, {len(F)} faces")

    # 2. Detect. Options are the dotted names of `pcofm detect --list-options`.
    result = pcofm.detect_symmetry(V, F, **{"basis.k": 60, "agd.num_sources": 80,
                                            "zoomout_start_k": 20})
    T = result.vertex_map
    print(f"path {result.path}, confidence {result.confidence:.2f}, "
          f"{len(result.pairs)} symmetric pairs, "
          f"{result.report['seconds_total']:.1f} s")

    # 3. Colour: v and T[v] share a hue; the two halves differ in lightness.
    colors = pcofm.symmetry_colors(V, F, T)
    # And a field of our own: x-coordinate rank, pulled back through the map
    # (f o T). On a correct map the left half shows the right half's colours.
    f = np.argsort(np.argsort(V[:, 0])) / len(V)
    cmap = matplotlib.colormaps["coolwarm"]

    # 4. Plot.
    fig = plt.figure(figsize=(12, 4.5))
    views = [(colors, "symmetry colours", 20, -60), (colors, "other side", 20, 120),
             (cmap(f[T])[:, :3], "x rank pulled back by T", 20, -60)]
    for i, (c, title, elev, azim) in enumerate(views):
        plot_mesh(fig.add_subplot(1, 3, i + 1, projection="3d"), V, F, c, title, elev, azim)
    fig.subplots_adjust(left=0, right=1, bottom=0, top=0.92, wspace=0)
    fig.savefig(args.out, dpi=80)
    print(f"wrote {args.out}")

    if not result.reliable:
        print("no reliable symmetry found", file=sys.stderr)
        return 1
    if truth is not None:
        # The demo shape is bent, so compare by geodesic distance to the truth.
        heat = pcofm.HeatGeodesics(V, F)
        sample = np.arange(0, len(V), 10)
        D = heat.distance_matrix(truth[sample])
        close = np.mean(D[T[sample], np.arange(len(sample))] < 0.05 * D.max())
        print(f"{100 * close:.1f}% of the vertices map within 5% of the diameter of the truth")
        if close < 0.9:
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
