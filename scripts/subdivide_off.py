#!/usr/bin/env python3
"""Midpoint (1-to-4) subdivision of a triangle mesh, for the memory test of
docs/reliability.md. Pure Python (no numpy); reads .off or .off.xz, writes .off.

    python3 scripts/subdivide_off.py IN.off[.xz] OUT.off [LEVELS]

Each level adds one vertex per edge and splits every triangle into four, so
#V grows about 4x per level. The output is written to OUT (put it in /tmp:
meshes derived from the data sets are not to be committed).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from off_file import read_off  # noqa: E402


def subdivide(verts, faces):
    verts = list(verts)
    mid = {}

    def midpoint(a, b):
        key = (a, b) if a < b else (b, a)
        m = mid.get(key)
        if m is None:
            pa, pb = verts[a], verts[b]
            m = len(verts)
            verts.append(((pa[0] + pb[0]) / 2, (pa[1] + pb[1]) / 2, (pa[2] + pb[2]) / 2))
            mid[key] = m
        return m

    out = []
    for a, b, c in faces:
        ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
        out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    return verts, out


def main():
    if len(sys.argv) not in (3, 4):
        raise SystemExit(__doc__)
    verts, faces = read_off(sys.argv[1])
    for _ in range(int(sys.argv[3]) if len(sys.argv) == 4 else 1):
        verts, faces = subdivide(verts, faces)
    with open(sys.argv[2], "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(verts), len(faces)))
        f.writelines("%.17g %.17g %.17g\n" % v for v in verts)
        f.writelines("3 %d %d %d\n" % t for t in faces)
    print("%s: %d vertices, %d faces" % (sys.argv[2], len(verts), len(faces)))


if __name__ == "__main__":
    main()
