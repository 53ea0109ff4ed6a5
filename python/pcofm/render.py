"""Shaded pictures of a mesh coloured by its symmetry, drawn offscreen with matplotlib.

    import pcofm.render
    pcofm.render.render(V, F, T=result.vertex_map, out="animal.png")

    python3 -m pcofm.render MESH --map T.txt --out F.png [--view ELEV,AZIM] [--size W,H]

Faces are coloured by the mean of their corners' colours (by default
pcofm.symmetry_colors(V, F, T): a vertex and its mirror share a hue, the two halves
differ in lightness) and shaded with a headlight (Lambert, plus ambient), painted
back to front. Needs matplotlib (Debian python3-matplotlib); runs headless (Agg).
"""

import argparse
import sys

import numpy as np


def _rotation(elev, azim):
    """World -> camera rotation for a camera at elevation/azimuth (degrees), y up."""
    a, e = np.radians(azim), np.radians(elev)
    ry = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    rx = np.array([[1, 0, 0], [0, np.cos(e), -np.sin(e)], [0, np.sin(e), np.cos(e)]])
    return rx @ ry


def _check(V, F, colors, T):
    import pcofm
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    if V.ndim != 2 or V.shape[1] != 3 or len(V) == 0:
        raise pcofm._error("V", f"expected a non-empty #V x 3 array, got shape {V.shape}")
    if F.ndim != 2 or F.shape[1] != 3 or len(F) == 0:
        raise pcofm._error("F", f"expected a non-empty #F x 3 array, got shape {F.shape}")
    if F.min() < 0 or F.max() >= len(V):
        raise pcofm._error("F", f"indices must lie in [0, {len(V)})")
    if colors is None:
        colors = (pcofm.symmetry_colors(V, F, T) if T is not None
                  else np.full((len(V), 3), 0.75))
    colors = np.asarray(colors, dtype=np.float64)
    if colors.shape != (len(V), 3):
        raise pcofm._error("colors", f"expected {len(V)} x 3, got shape {colors.shape}")
    return V, F, colors


def draw(ax, V, F, colors=None, T=None, view=(15.0, 30.0), ambient=0.3, aspect=1.0):
    """Draws the shaded mesh into a 2-D matplotlib Axes (see render for the arguments);
    aspect: the axes' width / height, to frame the mesh."""
    from matplotlib.collections import PolyCollection
    V, F, colors = _check(V, F, colors, T)
    P = (V - V.mean(axis=0)) @ _rotation(*view).T  # camera looks down -z
    tri = P[F]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    lengths = np.linalg.norm(normals, axis=1)
    keep = lengths > 0
    tri, normals, faces = tri[keep], normals[keep] / lengths[keep, None], F[keep]
    # Headlight: |n . view direction|, so that both orientations are lit.
    shade = ambient + (1 - ambient) * np.abs(normals[:, 2])
    face_colors = np.clip(colors[faces].mean(axis=1) * shade[:, None], 0, 1)
    order = np.argsort(tri[:, :, 2].mean(axis=1))  # far to near (larger z is nearer)
    ax.add_collection(PolyCollection(tri[order][:, :, :2], facecolors=face_colors[order],
                                     edgecolors="none", antialiased=False))
    lo, hi = P[:, :2].min(axis=0), P[:, :2].max(axis=0)
    pad = 0.05 * (hi - lo).max()
    cx, cy = (lo + hi) / 2
    half_h = max((hi[1] - lo[1]) / 2, (hi[0] - lo[0]) / 2 / aspect) + pad
    ax.set_xlim(cx - half_h * aspect, cx + half_h * aspect)
    ax.set_ylim(cy - half_h, cy + half_h)
    ax.set_axis_off()


def render(V, F, colors=None, T=None, out=None, view=(15.0, 30.0), size=(800, 600),
           background="white", ambient=0.3, title=None):
    """Draws the mesh; returns the matplotlib Figure (and saves it to `out` if given).

    V: #V x 3; F: #F x 3; colors: #V x 3 in [0, 1], or None for symmetry_colors(V, F, T)
    (T: the vertex map), or grey without T. view: (elevation, azimuth) in degrees, the
    mesh's y axis up (the generated shapes' convention). size: pixels.
    """
    import matplotlib
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    V, F, colors = _check(V, F, colors, T)
    dpi = 100
    fig = plt.figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
    ax = fig.add_axes([0, 0, 1, 1])
    ax.set_facecolor(background)
    fig.patch.set_facecolor(background)
    draw(ax, V, F, colors, view=view, ambient=ambient, aspect=size[0] / size[1])
    if title:
        ax.text(0.02, 0.97, title, transform=ax.transAxes, va="top", fontsize=10)
    if out is not None:
        fig.savefig(out, dpi=dpi, facecolor=background)
        plt.close(fig)
    return fig


def main(argv=None):
    import pcofm
    p = argparse.ArgumentParser(prog="python3 -m pcofm.render",
                                description="A shaded picture of a mesh coloured by its symmetry.")
    p.add_argument("mesh")
    p.add_argument("--map", help="vertex map (one index per line, pcofm detect --out-map)")
    p.add_argument("--out", required=True, help="image file (.png, .pdf, .svg)")
    p.add_argument("--view", default="15,30", help="ELEV,AZIM in degrees (default 15,30)")
    p.add_argument("--size", default="800,600", help="W,H in pixels")
    p.add_argument("--title")
    a = p.parse_args(argv)
    try:
        V, F = pcofm.load_mesh(a.mesh)
        T = None
        if a.map:
            try:
                T = np.loadtxt(a.map, dtype=np.int64, ndmin=1)
            except ValueError as e:
                raise pcofm._error(a.map, f"not a vertex map: {e}")
            if T.shape != (len(V),) or T.min() < 0 or T.max() >= len(V):
                raise pcofm._error(a.map, f"expected {len(V)} indices in [0, {len(V)})")
        view = tuple(float(x) for x in a.view.split(","))
        size = tuple(int(x) for x in a.size.split(","))
        if len(view) != 2 or len(size) != 2 or min(size) < 16:
            raise pcofm._error("--view/--size", "expected two numbers each, sizes >= 16")
        render(V, F, T=T, out=a.out, view=view, size=size, title=a.title)
    except pcofm.Error as e:
        print(f"pcofm render: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
