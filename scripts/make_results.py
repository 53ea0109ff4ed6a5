#!/usr/bin/env python3
"""Write docs/RESULTS.md from `pcofm bench` result directories.

    /usr/bin/python3 scripts/make_results.py --tosca-u DIR --tosca-kim DIR \\
        --scape-kim DIR [--out docs/RESULTS.md] [--img docs/img]

Every number in the file comes from the DIR/results.json files (and the
/usr/bin/time log next to each DIR, DIR.log, for the wall clock); the paper's
values are quoted as reference. The error curves are drawn by plot_bench.py.
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

# The paper's tables (reference values).
PAPER_T1 = {  # class: (LS, IR, Ours, LS mesh, IR mesh, Ours mesh)
    "cat": (61.8, 77.6, 86.1, "2/11", "6/11", "10/11"),
    "centaur": (74.0, 82.1, 94.6, "3/6", "3/6", "6/6"),
    "david": (65.9, 69.2, 87.8, "3/7", "3/7", "7/7"),
    "dog": (82.0, 86.6, 91.7, "7/9", "7/9", "8/9"),
    "horse": (88.2, 92.8, 95.1, "7/8", "7/8", "7/8"),
    "michael": (71.2, 73.1, 90.7, "12/20", "13/20", "17/20"),
    "victoria": (74.3, 80.6, 95.4, "5/11", "8/11", "11/11"),
    "wolf": (98.8, 99.8, 100, "3/3", "3/3", "3/3"),
    "all": (74.2, 80.0, 91.7, "42/75", "50/75", "69/75"),
}
PAPER_T2 = {  # class: (without, with, mesh without, mesh with)
    "cat": (76.2, 86.5, "6/11", "10/11"),
    "centaur": (80.5, 94.6, "5/6", "6/6"),
    "david": (84.1, 88.1, "5/7", "7/7"),
    "dog": (84.8, 91.8, "7/9", "8/9"),
    "horse": (82.8, 95.0, "6/8", "7/8"),
    "michael": (77.0, 90.7, "10/20", "17/20"),
    "victoria": (84.3, 95.5, "9/11", "11/11"),
    "wolf": (97.5, 100, "3/3", "3/3"),
    "all": (81.3, 91.8, "51/75", "69/75"),
}
PAPER_T3 = {  # class: (MT, BIM, Ours, MT mesh, BIM mesh, Ours mesh)
    "cat": (66, 93.7, 90.9, "6/11", "10/11", "10/11"),
    "centaur": (92, 100, 96.0, "6/6", "6/6", "6/6"),
    "david": (82, 97.4, 94.8, "4/7", "7/7", "7/7"),
    "dog": (91, 100, 93.2, "8/9", "9/9", "8/9"),
    "horse": (92, 97.1, 95.2, "8/8", "8/8", "7/8"),
    "michael": (87, 98.9, 94.6, "15/20", "20/20", "20/20"),
    "victoria": (83, 98.3, 98.7, "7/11", "11/11", "11/11"),
    "wolf": (100, 100, 100, "3/3", "3/3", "3/3"),
    "gorilla": (None, 98.9, 98.9, "-", "4/4", "4/4"),
    "all": (85, 98.02, 95.1, "57/75", "78/79", "76/79"),
}
PAPER_T4 = (82, 84.8, 91.7, "51/71", "54/71", "69/71")


# What each ablation method of the TOSCA U run switches off (docs/pipeline.md).
ABLATION = {
    "refine_zoomout=false": "ZoomOut refinement of C2",
    "restrict_to_parts=false": "part-restricted ConvertMap (plain nearest neighbours)",
    "pairs.pair_wks_threshold=0": "per-pair WKS check of P1",
    "pairs.union_distortion_factor=0": "partial symmetries joining P1",
    "zoomout_competes=false": "the unrefined C2's map competing with a doubtful ZoomOut map",
    "zoomout_symmetric=false": "symmetric ZoomOut steps, (C + C^T) / 2, for the detector's own hypothesis",
    "retry_unreliable=false": "retry of a doubtful map with a relaxed D_iso bound",
    "pairs.selection=union": "largest involution (back to the paper's union of ambiguous maps)",
    "orientation_weight=0": "orientation-reversing terms in Eq. 6",
    "compete_below=0": "candidates competing with a map of confidence below 0.95",
    "solver.name=ceres-lbfgs+solver.max_iterations=300+solver.start_iterations=0"
    "+solver.lbfgs_chart=orthonormal":
        "Eq. 6 solved to convergence (back to the default until December 2026: ceres-lbfgs "
        "stopped at 300 iterations, from the row-solve start)",
}


def load(d):
    if not d:
        return None
    p = os.path.join(d, "results.json")
    if not os.path.exists(p):
        sys.exit(f"make_results.py: {p}: missing (run pcofm bench first)")
    with open(p) as f:
        r = json.load(f)
    r["dir"] = d
    return r


def rate(shape, method):
    m = shape["methods"].get(method)
    if m is None or m.get("failed"):
        return 0.0
    return m["rate"]


def stats(shapes, method):
    rates = [rate(s, method) for s in shapes if method in s["methods"]]
    if not rates:
        return None
    return 100.0 * sum(rates) / len(rates), sum(r > 0.75 for r in rates), len(rates)


def classes(res):
    return sorted({s["class"] for s in res["shapes"]})


def cell(st):
    return "-" if st is None else f"{st[0]:.1f}"


def mcell(st):
    return "-" if st is None else f"{st[1]}/{st[2]}"


def ref(v):
    return "-" if v is None else (f"{v:.1f}" if isinstance(v, float) else str(v))


# The default until December 2026: Eq. 6 stopped at 300 L-BFGS iterations (an ablation
# row on U, a column beside ours on TOSCA Kim and SCAPE).
LIMITED = ("ours+solver.name=ceres-lbfgs+solver.max_iterations=300+solver.start_iterations=0"
           "+solver.lbfgs_chart=orthonormal")
LABELS = {LIMITED: "ours (lbfgs-300)"}


def label(m):
    return LABELS.get(m, m)


def solve_seconds(res, method):
    """Per shape: seconds of the C1 and C2 solves of the method (from its stage times)."""
    out = []
    for s in res["shapes"]:
        m = s["methods"].get(method)
        if m and not m.get("failed"):
            st = m.get("stages", {})
            out.append(st.get("optimize_c1", 0.0) + st.get("optimize_c2", 0.0))
    return out


def converged_counts(res, method):
    """(solves that converged, solves) over the method's runs, when recorded."""
    ok = total = 0
    for s in res["shapes"]:
        m = s["methods"].get(method, {})
        for v in m.get("solves", {}).values():
            total += 1
            ok += bool(v.get("converged"))
    return ok, total


def per_class(res, methods, paper, paper_cols):
    """Rows: class, our methods' rate, paper's rates, our mesh rates, paper's mesh rates."""
    rows = []
    n = len(paper_cols)
    for c in classes(res) + ["all"]:
        sub = res["shapes"] if c == "all" else [s for s in res["shapes"] if s["class"] == c]
        st = [stats(sub, m) for m in methods]
        p = paper.get(c, (None,) * (2 * n))
        name = "**average**" if c == "all" else c
        rows.append("| " + " | ".join([name] + [cell(s) for s in st] + [ref(v) for v in p[:n]] +
                                      [mcell(s) for s in st] + [ref(v) for v in p[n:]]) + " |")
    head = ("| class | " + " | ".join(label(m) for m in methods) + " | " +
            " | ".join(f"paper {c}" for c in paper_cols) + " | " +
            " | ".join(f"{label(m)} mesh" for m in methods) + " | " +
            " | ".join(f"paper {c} mesh" for c in paper_cols) + " |")
    sep = "|" + "---|" * (1 + 2 * len(methods) + 2 * n)
    return "\n".join([head, sep] + rows)


def failures(res, method):
    out = []
    for s in sorted(res["shapes"], key=lambda s: rate(s, method)):
        r = rate(s, method)
        if r > 0.75:
            break
        m = s["methods"].get(method, {})
        out.append(f"{s['name']} {100 * r:.1f}% (path {m.get('path', '?')}, "
                   f"confidence {m.get('confidence', 0):.2f})")
    return out


def times(res, method):
    """Per shape: load + preparation + the method, seconds."""
    t = []
    for s in res["shapes"]:
        m = s["methods"].get(method)
        if m is None:
            continue
        t.append(s.get("load_seconds", 0) + s.get("prepare_seconds", 0) + m.get("seconds", 0))
    return t


def wall_clock(res):
    log = res["dir"].rstrip("/") + ".log"
    try:
        txt = open(log).read()
    except OSError:
        return None
    m = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([0-9:.]+)", txt)
    if not m:
        return None
    parts = [float(x) for x in m.group(1).split(":")]
    sec = 0.0
    for x in parts:
        sec = sec * 60 + x
    u = re.search(r"User time \(seconds\): ([0-9.]+)", txt)
    return sec, float(u.group(1)) if u else None


def moved(res, a, b):
    """(shapes where method a scores 5 points more than b, shapes where it scores 5 less)."""
    up = sum(rate(x, a) - rate(x, b) > 0.05 for x in res["shapes"])
    down = sum(rate(x, b) - rate(x, a) > 0.05 for x in res["shapes"])
    return up, down


def confident_wrong(res, method):
    """Maps at or below 75% that exit 0: the run's own reliable flag (confidence >=
    min_confidence), or confidence >= 0.5 (the default until December 21) where a run
    did not record it."""
    def exits_0(m):
        return m["reliable"] if "reliable" in m else m.get("confidence", 0) >= 0.5
    return sum(rate(x, method) <= 0.75 and exits_0(x["methods"][method])
               for x in res["shapes"] if method in x["methods"])


def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2] if xs else 0.0


def machine():
    cpu = "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def curves(res, img, name):
    os.makedirs(img, exist_ok=True)
    out = os.path.join(img, f"curves_{name}.png")
    subprocess.run([sys.executable, os.path.join(HERE, "plot_bench.py"), res["dir"], "--out", out,
                    "--no-classes"], check=True, stdout=subprocess.DEVNULL)
    return out


CONF_BINS = (0.0, 0.1, 0.3, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0001)
CONF_THRESHOLDS = (0.3, 0.4, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8)


def confidence_tables(runs, w):
    """Confidence bins against the fraction of correct maps (rate > 75%), and what each
    min_confidence would trade: confident wrong maps (exit 0) against correct ones
    flagged (exit 3)."""
    obs = {}  # label -> [(confidence, correct)]
    for lbl, res in runs:
        obs[lbl] = [(s["methods"]["ours"].get("confidence", 0.0), rate(s, "ours") > 0.75)
                    for s in res["shapes"] if "ours" in s["methods"]]
    labels = [lbl for lbl, _ in runs]
    w("| confidence | " + " | ".join(f"{lbl}: correct / maps" for lbl in labels)
      + " | all: correct |")
    w("|---|" + "---|" * (len(labels) + 1))
    for lo, hi in zip(CONF_BINS[:-1], CONF_BINS[1:]):
        cells, good, total = [], 0, 0
        for lbl in labels:
            inb = [c for conf, c in obs[lbl] if lo <= conf < hi]
            cells.append(f"{sum(inb)} / {len(inb)}")
            good += sum(inb)
            total += len(inb)
        name = f"[{lo:.1f}, {min(hi, 1.0):.1f}" + ("]" if hi > 1 else ")")
        w(f"| {name} | " + " | ".join(cells) + " | "
          + (f"{100.0 * good / total:.0f}%" if total else "-") + " |")
    w("")
    allobs = [o for lbl in labels for o in obs[lbl]]
    wrong = sum(1 for _, c in allobs if not c)
    right = len(allobs) - wrong
    w(f"What `min_confidence` trades, over these {len(allobs)} maps ({wrong} wrong, "
      f"{right} correct): a wrong map at or above it exits 0 (a confident wrong answer), "
      "a correct one below it exits 3.\n")
    w("| min_confidence | confident wrong (exit 0) | correct flagged (exit 3) |")
    w("|---|---|---|")
    for t in CONF_THRESHOLDS:
        cw = sum(1 for conf, c in allobs if not c and conf >= t)
        cf = sum(1 for conf, c in allobs if c and conf < t)
        mark = " (default)" if t == 0.7 else ""
        w(f"| {t:.2f}{mark} | {cw} / {wrong} | {cf} / {right} ({100.0 * cf / max(right, 1):.1f}%) |")
    w("")


def basis_note(runs):
    """Which eigenbasis the default method's runs used (bench records it per method
    since the coarse-to-fine basis exists; runs without the record predate it)."""
    counts = {}
    for res in runs:
        for s in res["shapes"]:
            m = s["methods"].get("ours")
            if m is None or m.get("failed"):
                continue
            b = m.get("basis", {}).get("method", "unrecorded")
            counts[b] = counts.get(b, 0) + 1
    if set(counts) == {"unrecorded"}:
        return ("Eigenbasis: these runs predate the coarse-to-fine basis (docs/geometry.md), "
                "so every shape used the exact one (`basis.method=exact`). Today's default, "
                "`auto`, uses the coarse-to-fine basis from 20,000 vertices on; "
                "docs/geometry.md compares the two on the same shapes (TOSCA U 96.71% -> "
                "96.55%, TOSCA Kim 96.96% -> 97.00%, SCAPE unchanged). They also predate "
                "`solve_k` = 50 (since December 21 C1 and C2 are solved on Eq. 6's leading "
                "50 x 50 block; docs/pipeline.md, section 1.4, has the two side by side: "
                "TOSCA U 96.57% -> 96.49%, TOSCA Kim 97.00% -> 96.85%, SCAPE 93.27% both), "
                "and the unrefined map competing with a doubtful ZoomOut map, the retry of a "
                "doubtful map and `min_confidence` = 0.7 (December 21; docs/pipeline.md has "
                "them side by side with the run before: SCAPE 93.27% (64/71) -> 95.93% "
                "(68/71), TOSCA Kim 96.85% -> 97.44% (78/80), TOSCA U 96.49% -> 97.07% "
                "(75/76), and the confidence bins of those maps, with no confident wrong "
                "answer at 0.7).\n")
    parts = ", ".join(f"{b} on {n}" for b, n in sorted(counts.items()))
    return f"Eigenbasis of the default method's runs: {parts} shapes (docs/geometry.md).\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tosca-u", required=True)
    ap.add_argument("--tosca-kim")
    ap.add_argument("--scape-kim")
    ap.add_argument("--out", default="docs/RESULTS.md")
    ap.add_argument("--img", default="docs/img")
    ap.add_argument("--data-dir", default=os.environ.get("PCOFM_DATA_DIR", "../shared/data"),
                    help="benchmark data, for the pictures of the failures")
    a = ap.parse_args()
    tu, tk, sk = load(a.tosca_u), load(a.tosca_kim), load(a.scape_kim)
    docs = os.path.dirname(os.path.abspath(a.out))
    L = []
    w = L.append
    w("# Results\n")
    w("Generated by `scripts/make_results.py` from `pcofm bench` runs; do not edit by hand. "
      "The commands are in [Reproducing](#reproducing). Rates are average correspondence "
      "rates in % (a point is correct when its geodesic error is below eps = "
      "sqrt(area / (20 pi)), in raw mesh units as in Kim et al.); mesh rates count the "
      "shapes whose rate is above 75%. Paper values are quoted from its tables as "
      "reference.\n")
    w("Methods: **ours** is pcofm's default pipeline (docs/pipeline.md); **paper** is "
      "Algorithm 1 as published, run by pcofm (`pairs.selection=union`, no ZoomOut, no "
      "per-pair WKS check, no part-restricted conversion, no orientation terms, no retry, "
      "solver run to convergence, "
      "everything else shared); "
      "**ls** / **ir** are the paper's section 5.1 baselines (least squares of Eq. 3 + 4, "
      "and LS followed by 20 functional-map ICP iterations on 2,000 sampled vertices) with the "
      "paper's constraints and "
      "conversion; `-novote` skips the electors' vote. All methods of a run share each "
      "shape's eigenbasis and descriptors. (The paper's Table 1 uses lambda = 1; pcofm's "
      "runs use lambda = 0.1 everywhere.)\n")
    w(basis_note([r for r in (tu, tk, sk) if r]))

    w("## Table 1: LS, IR and the orthonormal map on U (TOSCA without gorilla)\n")
    m1 = [m for m in ("ls", "ir", "paper", "ours") if m in tu["methods"]]
    w(per_class(tu, m1, PAPER_T1, ["LS", "IR", "Ours"]) + "\n")
    w("## Table 2: without and with the voting scheme, on U\n")
    m2 = [m for m in ("paper-novote", "paper", "ours-novote", "ours") if m in tu["methods"]]
    w(per_class(tu, m2, PAPER_T2, ["without", "with"]) + "\n")
    abl = [m for m in tu["methods"] if m.startswith("ours+")]
    if abl:
        w("## Ablation: one departure from the paper switched off at a time, on U\n")
        w("Each row is `ours` with one option changed (`pcofm bench --methods ours+NAME=VALUE`; "
          "docs/pipeline.md explains each departure). Same run, same shapes, same "
          "preparation.\n")
        w("| method | what is switched off | rate | mesh rate | rate - ours |")
        w("|---|---|---|---|---|")
        base = stats(tu["shapes"], "ours")
        w(f"| ours | nothing | {cell(base)} | {mcell(base)} | |")
        for m in abl:
            st = stats(tu["shapes"], m)
            what = ABLATION.get(m[len("ours+"):], "")
            w(f"| {label(m)} | {what} | {cell(st)} | {mcell(st)} | {st[0] - base[0]:+.1f} |")
        w("")
    if tk:
        w("## Table 3: TOSCA with Kim et al.'s ground truth (gorilla included)\n")
        m3 = [m for m in ("paper", LIMITED, "ours") if m in tk["methods"]]
        w(per_class(tk, m3, PAPER_T3, ["MT", "BIM", "Ours"]) + "\n")
        comp = [x["name"] for x in tk["shapes"] if x.get("gt_numbering") == "component"]
        if comp:
            w(f"Kim's points of {', '.join(comp)} are read in the numbering of the mesh's "
              "largest connected component (`--gt-numbering auto`): read in the file's "
              "numbering they fall on teeth and on vertices no face uses "
              "([docs/benchmark.md](benchmark.md#data)).\n")
    if sk:
        w("## Table 4: SCAPE with Kim et al.'s ground truth\n")
        m4 = [m for m in ("paper", LIMITED, "ours") if m in sk["methods"]]
        st = [stats(sk["shapes"], m) for m in m4]
        w("| | " + " | ".join(label(m) for m in m4) + " | paper MT | paper BIM | paper Ours |")
        w("|---|" + "---|" * (len(m4) + 3))
        w("| corr. rate | " + " | ".join(cell(s) for s in st) + " | " +
          " | ".join(ref(v) for v in PAPER_T4[:3]) + " |")
        w("| mesh rate | " + " | ".join(mcell(s) for s in st) + " | " +
          " | ".join(PAPER_T4[3:]) + " |\n")

    all_runs = [(lbl, r) for lbl, r in (("TOSCA U", tu), ("TOSCA Kim", tk), ("SCAPE Kim", sk)) if r]
    runs = [(lbl, r) for lbl, r in all_runs if LIMITED in r["methods"]]
    if runs:
        w("## Eq. 6 solved to convergence, beside the 300-iteration limit\n")
        w("`ours` solves C1 and C2 with `riemannian-trust-region` to a relative Riemannian "
          "gradient of 1e-8; `ours (lbfgs-300)` is the default until December 2026 "
          "(ceres-lbfgs stopped at 300 iterations, from the row-solve start, "
          "`--methods ours+" + LIMITED[len("ours+"):] + "`). Same runs, same shapes, same "
          "preparation; solve seconds are the C1 + C2 stages per shape (median), with the "
          "other method of the run on the second core.\n")
        w("| run | ours rate | lbfgs-300 rate | ours mesh | lbfgs-300 mesh | shapes +5 pts "
          "| shapes -5 pts | ours solves converged | lbfgs-300 solves converged "
          "| ours C1+C2 s | lbfgs-300 C1+C2 s |")
        w("|---|---|---|---|---|---|---|---|---|---|---|")
        for lbl, r in runs:
            a_, b_ = stats(r["shapes"], "ours"), stats(r["shapes"], LIMITED)
            up, down = moved(r, "ours", LIMITED)
            ca, cb = converged_counts(r, "ours"), converged_counts(r, LIMITED)
            conv = lambda c: "-" if c[1] == 0 else f"{c[0]}/{c[1]}"
            w(f"| {lbl} | {cell(a_)} | {cell(b_)} | {mcell(a_)} | {mcell(b_)} | {up} | {down} "
              f"| {conv(ca)} | {conv(cb)} | {median(solve_seconds(r, 'ours')):.2f} "
              f"| {median(solve_seconds(r, LIMITED)):.2f} |")
        w("")

    alone = "ours+compete_below=0"
    runs = [(lbl, r) for lbl, r in all_runs if alone in r["methods"]]
    if runs:
        w("## Candidates competing with a doubtful map, beside the one answer\n")
        w("`ours` lets the other candidates (the invariant set's next involutions and "
          "sign-pattern starts) compete when its map's confidence is below 0.95 "
          "(`compete_below`, docs/pipeline.md); `compete_below=0` is the one answer of "
          "Algorithm 1 (the default until December 2026). Same runs, same shapes. A "
          "confident wrong answer is a map at or below 75% that exits 0 (confidence >= "
          "`min_confidence`: 0.5 until December 21, 0.7 since). Times: load + preparation + the method, per shape.\n")
        w("| run | ours rate | one answer rate | ours mesh | one answer mesh | shapes that "
          "competed | shapes +5 pts | shapes -5 pts | confident wrong: ours | one answer "
          "| median s: ours | one answer | sum min: ours | one answer |")
        w("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for lbl, r in runs:
            a_, b_ = stats(r["shapes"], "ours"), stats(r["shapes"], alone)
            up, down = moved(r, "ours", alone)
            ran = sum("candidates" in x["methods"].get("ours", {}).get("stages", {})
                      for x in r["shapes"])

            ta, tb = times(r, "ours"), times(r, alone)
            w(f"| {lbl} | {cell(a_)} | {cell(b_)} | {mcell(a_)} | {mcell(b_)} | {ran} | {up} "
              f"| {down} | {confident_wrong(r, 'ours')} | {confident_wrong(r, alone)} | {median(ta):.1f} | "
              f"{median(tb):.1f} | {sum(ta) / 60:.1f} | {sum(tb) / 60:.1f} |")
        w("")

    w("## Targets\n")
    w("| target | measured | met |")
    w("|---|---|---|")
    s = stats(tu["shapes"], "ours")
    w(f"| U: rate >= 92.0, mesh rate >= 70/76 | {s[0]:.1f}, {s[1]}/{s[2]} | "
      f"{'yes' if s[0] >= 92 and s[1] >= 70 else 'no'} |")
    if tk:
        s = stats(tk["shapes"], "ours")
        w(f"| TOSCA Kim: rate >= 95.0 | {s[0]:.1f}, {s[1]}/{s[2]} | {'yes' if s[0] >= 95 else 'no'} |")
    if sk:
        s = stats(sk["shapes"], "ours")
        w(f"| SCAPE Kim: rate >= 92.0 | {s[0]:.1f}, {s[1]}/{s[2]} | {'yes' if s[0] >= 92 else 'no'} |")
    cw = [(lbl, confident_wrong(r, "ours")) for lbl, r in (("TOSCA U", tu), ("TOSCA Kim", tk),
                                                          ("SCAPE Kim", sk)) if r]
    total = sum(n for _, n in cw)
    w("| confident wrong answers (<= 75%, exit 0): 0 | "
      + ", ".join(f"{lbl} {n}" for lbl, n in cw) + f" | {'yes' if total == 0 else 'no'} |")
    w("")

    w("## Confidence against correctness\n")
    w("`confidence` (docs/pipeline.md, the verification) is computed from the map alone. "
      "A map is correct here when its correspondence rate is above 75%. TOSCA U and "
      "TOSCA Kim are the same shapes under two ground truths.\n")
    confidence_tables([(lbl, res) for lbl, res in (("TOSCA U", tu), ("TOSCA Kim", tk),
                                                  ("SCAPE Kim", sk)) if res], w)

    w("## Run time\n")
    w(f"Machine: {machine()}. The runs shared the machine with other work (compilers, "
      "fuzzers of other engineers), so wall-clock times are upper bounds; CPU (user) time "
      "is the steadier figure.\n")
    w("| run | shapes | methods | wall clock | CPU (user) | ours per shape, median | ours, sum over shapes |")
    w("|---|---|---|---|---|---|---|")
    no_log = False
    for lbl, res in all_runs:
        wc = wall_clock(res)
        no_log = no_log or not wc
        t = times(res, "ours")
        wcs = "-" if not wc else f"{wc[0] / 60:.1f} min"
        cpu = "-" if not wc or wc[1] is None else f"{wc[1] / 60:.1f} min"
        w(f"| {lbl} | {len(res['shapes'])} | {', '.join(label(m) for m in res['methods'])} | {wcs} | {cpu} | "
          f"{median(t):.1f} s | {sum(t) / 60:.1f} min |")
    if no_log:
        w("\n`-`: no /usr/bin/time log next to the run's directory (DIR.log), e.g. a run "
          "finished in parts with `--resume`; the per-shape times are complete.")
    w("\nThe paper reports 67.1 min for all TOSCA shapes with its MATLAB implementation, and "
      "365.5 min for Blended Intrinsic Maps (C++). `ours, sum over shapes` is the time one "
      "process spends per shape (load, preparation, the method) added over the shapes; "
      "with `--jobs 2` the wall clock of a one-method run is about half of it.\n")

    w("## Error curves\n")
    for lbl, res, nm in (("TOSCA U", tu, "tosca_u"), ("TOSCA Kim", tk, "tosca_kim"),
                           ("SCAPE Kim", sk, "scape_kim")):
        if res:
            p = curves(res, a.img, nm)
            w(f"![{lbl}]({os.path.relpath(p, docs)})\n")

    w("## Where it fails\n")
    fail_png = os.path.join(a.img, "failures_tosca_u.png")
    if os.path.isdir(a.data_dir):
        subprocess.run([sys.executable, os.path.join(HERE, "plot_failures.py"), tu["dir"],
                        "--data-dir", a.data_dir, "--out", fail_png], check=True,
                       stdout=subprocess.DEVNULL)
        w(f"![the four lowest TOSCA U shapes]({os.path.relpath(fail_png, docs)})\n")
    for lbl, res in (("TOSCA U", tu), ("TOSCA Kim", tk), ("SCAPE Kim", sk)):
        if not res:
            continue
        f = failures(res, "ours")
        w(f"- {lbl}: " + ("none below 75%." if not f else "; ".join(f) + "."))
    w("")
    w("The causes, and what addresses them, are discussed in "
      "[docs/pipeline.md](pipeline.md#where-it-fails-and-why).\n")
    w("## Reproducing\n")
    w("```")
    w("B=build/bin/pcofm")
    w("/usr/bin/time -v $B bench --dataset tosca --gt u --methods "
      + ",".join(tu["methods"]) + " --jobs 2 --out R/tosca-u 2> R/tosca-u.log")
    if tk:
        w("/usr/bin/time -v $B bench --dataset tosca --gt kim --methods "
          + ",".join(tk["methods"]) + " --jobs 2 --out R/tosca-kim 2> R/tosca-kim.log")
    if sk:
        w("/usr/bin/time -v $B bench --dataset scape --gt kim --methods "
          + ",".join(sk["methods"]) + " --jobs 2 --out R/scape-kim 2> R/scape-kim.log")
    w("/usr/bin/python3 scripts/make_results.py --tosca-u R/tosca-u --tosca-kim R/tosca-kim "
      "--scape-kim R/scape-kim --data-dir DATA")
    w("```")
    w("`--data-dir` (or `$PCOFM_DATA_DIR`) points at the benchmark data, which pcofm does not "
      "distribute. Per-shape results (every point's error, every stage's seconds) are in "
      "R/*/shapes/*.json and R/*/results.csv. Spreading a run over machines: "
      "`--shard I/N` on each, then `pcofm bench --merge R1 R2 ... --out R` (docs/benchmark.md).")
    with open(a.out, "w") as f:
        f.write("\n".join(L) + "\n")
    print(a.out)


if __name__ == "__main__":
    main()
