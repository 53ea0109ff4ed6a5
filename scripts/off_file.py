"""Reading OFF meshes (.off or .off.xz) for the helper scripts, without numpy.

    from off_file import read_off
    verts, faces = read_off("cat0.off.xz")   # [(x, y, z)], [(a, b, c)]

Polygons are fanned into triangles. A file that does not start with an OFF
header raises SystemExit naming the file.
"""
import lzma


def read_off(path):
    opener = lzma.open if path.endswith(".xz") else open
    with opener(path, "rt") as f:
        tokens = []
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line:
                tokens.extend(line.split())
    if not tokens or not tokens[0].upper().endswith("OFF"):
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
