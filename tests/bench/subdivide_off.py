#!/usr/bin/env python3
"""Midpoint (1-to-4) subdivision of a triangle mesh, for the memory test of
docs/reliability.md. Pure Python (no numpy); reads .off or .off.xz, writes .off.

    python3 tests/bench/subdivide_off.py IN.off[.xz] OUT.off [LEVELS]

Each level adds one vertex per edge and splits every triangle into four, so
#V grows about 4x per level. The output is written to OUT (put it in /tmp:
meshes derived from the data sets are not to be committed).
"""
import lzma
import sys


def read_off(path):
    opener = lzma.open if path.endswith(".xz") else open
    with opener(path, "rt") as f:
        tokens = []
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line:
                tokens.extend(line.split())
    if not tokens[0].endswith("OFF"):
        raise SystemExit(path + ": not an OFF file")
    pos = 1
    nv, nf = int(tokens[pos]), int(tokens[pos + 1])
    pos += 3
    verts = []
    for _ in range(nv):
        verts.append(tuple(float(t) for t in tokens[pos:pos + 3]))
        pos += 3
    faces = []
    for _ in range(nf):
        n = int(tokens[pos])
        idx = [int(t) for t in tokens[pos + 1:pos + 1 + n]]
        pos += 1 + n
        for k in range(1, n - 1):
            faces.append((idx[0], idx[k], idx[k + 1]))
    return verts, faces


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
