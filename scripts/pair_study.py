#!/usr/bin/python3
"""Which invariant-set pairs are true mirror pairs, and how their descriptors differ.

    scripts/pair_study.py --reports R --data-dir ../shared/data [--remeshed M] [--min-wks 0.5]

R holds one directory per data set, each with `pcofm detect --report` JSON files named
after the shape (R/native/cat0.json, R/tosca-kim-isotropic-6000/cat0.json, ...). A
directory other than `native` is a remeshed TOSCA set written by remesh_dataset under
M/<name>/ (its meshes are read from there). For every pair of invariant-set points of
every report it decides from TOSCA's dense ground truth (tosca/symmetry/<class>.map,
carried to a remeshed mesh through the nearest original vertex) whether the two points
are mirror images (each within eps / 2 of the other's mirror point), and prints the
mutual best WKS matches whose WKS difference is at least --min-wks, true and false,
with their HKS difference: the numbers behind `pairs.pair_hks_max`
(docs/benchmark.md, "Another triangulation"). Needs numpy and the Python module
(build/python on PYTHONPATH).
"""
import argparse
import json
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "build", "python"))
import pcofm  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reports", required=True)
    ap.add_argument("--data-dir", default="../shared/data")
    ap.add_argument("--remeshed", default="")
    ap.add_argument("--min-wks", type=float, default=0.5)
    a = ap.parse_args()
    tosca = os.path.join(a.data_dir, "tosca")
    meshes, maps = {}, {}

    def mesh(path):
        if path not in meshes:
            meshes[path] = pcofm.load_mesh(path)[:2]
        return meshes[path]

    def mirror_map(cls):
        if cls not in maps:
            with open(os.path.join(tosca, "symmetry", cls + ".map")) as f:
                maps[cls] = np.array([int(x) for x in f.read().split()])
        return maps[cls]

    rows = []
    for name in sorted(os.listdir(a.reports)):
        folder = os.path.join(a.reports, name)
        if not os.path.isdir(folder):
            continue
        for f in sorted(os.listdir(folder)):
            if not f.endswith(".json"):
                continue
            stem = f[:-5]
            cls = re.sub(r"\d+$", "", stem)
            if not os.path.exists(os.path.join(tosca, "symmetry", cls + ".map")):
                continue  # gorilla: no dense ground truth
            with open(os.path.join(folder, f)) as fh:
                r = json.load(fh)
            Vn, _ = mesh(os.path.join(tosca, stem + ".off.xz"))
            if name == "native":
                V, F = mesh(os.path.join(tosca, stem + ".off.xz"))
            else:
                V, F = mesh(os.path.join(a.remeshed, name, stem + ".off"))
            eps = np.sqrt(pcofm.surface_area(V, F) / (20 * np.pi))
            inv = r["invariant_set"]
            d = r["invariant_set_differences"]
            W, H = np.array(d["wks"]), np.array(d["hks"])
            P = V[inv]
            M = []
            for v in inv:
                n = v if name == "native" else int(np.argmin(((Vn - V[v]) ** 2).sum(1)))
                M.append(Vn[mirror_map(cls)[n]])
            M = np.array(M)
            for i in range(len(inv)):
                for j in range(i + 1, len(inv)):
                    true = (np.linalg.norm(M[i] - P[j]) < 0.5 * eps and
                            np.linalg.norm(M[j] - P[i]) < 0.5 * eps)
                    wi, wj = W[i].copy(), W[j].copy()
                    wi[i] = wj[j] = np.inf
                    mutual = int(np.argmin(wi)) == j and int(np.argmin(wj)) == i
                    if mutual and W[i, j] >= a.min_wks:
                        rows.append((bool(true), name, stem, W[i, j], H[i, j]))
    for label, want in (("true mirror pairs", True), ("not mirror pairs", False)):
        sel = sorted((r for r in rows if r[0] == want), key=lambda r: r[4])
        print(f"{label}: {len(sel)} mutual best WKS matches with WKS difference >= {a.min_wks}")
        for _, name, stem, w, h in sel:
            print(f"  {name:28s} {stem:12s} WKS {w:.3f}  HKS {h:.3f}")


if __name__ == "__main__":
    main()
