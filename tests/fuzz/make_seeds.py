#!/usr/bin/env python3
"""Writes the small seed corpora under tests/data/fuzz/<target>/ (our own files).

Every input starts with one flag byte (see tests/fuzz/fuzz_targets.h); for
mesh_fuzzer its bits 3.. pick the format. Run from the repository root:
    python3 tests/fuzz/make_seeds.py
"""
import os
import struct

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "fuzz")

V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def off():
    s = "OFF\n# tetrahedron\n4 4 6\n" + "".join("%g %g %g\n" % v for v in V)
    return s + "".join("3 %d %d %d\n" % f for f in F)


def coff_quad():
    s = "COFF\n5 2 0\n" + "".join("%g %g %g 255 0 0 255\n" % v for v in V + [(1, 1, 0)])
    return s + "4 0 1 4 2\n3 0 1 3 0.5 0.5 0.5\n"


def off_binary():
    b = b"OFF BINARY\n" + struct.pack(">3i", 4, 4, 6)
    for v in V:
        b += struct.pack(">3f", *v)
    for f in F:
        b += struct.pack(">4i", 3, *f) + struct.pack(">i", 0)
    return b


def obj():
    s = "# tetrahedron\no t\n" + "".join("v %g %g %g\n" % v for v in V)
    s += "vt 0 0\nvn 0 0 1\n"
    s += "f 1/1/1 3/1/1 2/1/1\nf 1//1 2//1 4//1\nf -4 -1 -2\nf 2 3 \\\n 4\n"
    return s


def ply_ascii():
    s = ("ply\nformat ascii 1.0\ncomment c\nelement vertex 4\nproperty float x\n"
         "property float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
         "property uchar blue\nelement face 4\nproperty list uchar int vertex_indices\n"
         "element edge 1\nproperty int a\nproperty int b\nend_header\n")
    s += "".join("%g %g %g 10 20 30\n" % v for v in V)
    s += "".join("3 %d %d %d\n" % f for f in F) + "0 1\n"
    return s


def ply_binary(endian):
    tag = "binary_little_endian" if endian == "<" else "binary_big_endian"
    h = ("ply\nformat %s 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
         "property double z\nproperty short quality\nelement face 4\n"
         "property list ushort uint vertex_index\nend_header\n" % tag).encode()
    for v in V:
        h += struct.pack(endian + "3dh", *v, 7)
    for f in F:
        h += struct.pack(endian + "H3I", 3, *f)
    return h


def stl_ascii():
    s = "solid t\n"
    for f in F:
        s += " facet normal 0 0 0\n  outer loop\n"
        s += "".join("   vertex %g %g %g\n" % V[i] for i in f)
        s += "  endloop\n endfacet\n"
    return s + "endsolid t\nsolid u\nendsolid u\n"


def stl_binary():
    b = b"binary stl".ljust(80, b" ") + struct.pack("<I", len(F))
    for f in F:
        b += struct.pack("<3f", 0, 0, 0)
        for i in f:
            b += struct.pack("<3f", *V[i])
        b += struct.pack("<H", 0)
    return b


def options_json():
    return '{"basis": {"k": 40}, "voting": {"asym_factor": 0.05}, "use_voting": true}'


def options_flat():
    return '{"solver.name": "wen-yin", "lambda": 0.2, "clean.orient_faces": false}'


def options_yaml():
    return "# options\nbasis:\n  k: 30\nsolver:\n  name: ceres-lbfgs\nlambda: 0.1\nuse_voting: no\n"


def b(x):
    return x if isinstance(x, bytes) else x.encode()


def write(target, name, flag, data):
    d = os.path.join(ROOT, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(bytes([flag]) + b(data))


MESHES = {
    "off": [("tet.off", off()), ("coff_quad.off", coff_quad()), ("binary.off", off_binary())],
    "obj": [("tet.obj", obj())],
    "ply": [("ascii.ply", ply_ascii()), ("le.ply", ply_binary("<")), ("be.ply", ply_binary(">"))],
    "stl": [("ascii.stl", stl_ascii()), ("binary.stl", stl_binary())],
}
FORMAT_INDEX = {"off": 1, "obj": 2, "ply": 3, "stl": 4}

for fmt, files in MESHES.items():
    for name, data in files:
        write(fmt + "_fuzzer", name, 1, data)
        write("mesh_fuzzer", name, (FORMAT_INDEX[fmt] << 3) | 1, data)
        write("mesh_fuzzer", "auto_" + name, 0, data)
write("options_fuzzer", "nested.json", 0, options_json())
write("options_fuzzer", "flat.json", 0, options_flat())
write("options_fuzzer", "basic.yaml", 1, options_yaml())
