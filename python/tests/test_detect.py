"""detect_symmetry end to end, on a bent mirror-built animal whose intrinsic
symmetry is known, and against the CLI on the same mesh."""
import json
import subprocess

import numpy as np
import pytest

import pcofm
from conftest import SMALL, fraction_close


@pytest.fixture(scope="module")
def detected(animal):
    stages = []
    result = pcofm.detect_symmetry(animal["V"], animal["F"], options=SMALL,
                                   progress=lambda name, seconds: stages.append(name))
    return result, stages


def test_finds_the_known_symmetry(animal, detected):
    result, _ = detected
    V, F, truth = animal["V"], animal["F"], animal["symmetry"]
    T = result.vertex_map
    assert T.dtype == np.int32 and T.shape == (len(V),)
    assert result.reliable and result.confidence >= 0.5
    assert fraction_close(V, F, T, truth, tol=0.05) > 0.9
    C = result.functional_map
    assert C.shape == (60, 60)
    # C2 went through ZoomOut (pointwise maps pushed to functions): not exactly
    # orthogonal. C1 comes from the solver on the orthogonal group: it is.
    assert np.isfinite(C).all()
    assert pcofm.orthogonality_error(result.C1) < 1e-8
    assert result.pairs.ndim == 2 and result.pairs.shape[1] == 2 and len(result.pairs) >= 1
    # Each pair of P1 is (close to) a pair of the true map.
    for a, b in result.pairs:
        d = pcofm.geodesic_distance(V, F, [int(truth[a])])
        assert d[b] < 0.05 * d.max()


def test_report_is_the_cli_report(animal, detected, tmp_path, cli):
    result, _ = detected
    report = result.report
    assert isinstance(report, dict)
    assert report["path"] == result.path
    assert report["counts"]["pairs_p1"] == len(result.pairs)
    assert report["counts"]["voted_pairs_p2"] == len(result.voted_pairs)
    assert report["options"]["basis"]["k"] == 60
    mesh = str(tmp_path / "animal.off")
    pcofm.save_mesh(mesh, animal["V"], animal["F"])
    out_map, out_report = tmp_path / "map.txt", tmp_path / "report.json"
    args = [cli, "detect", mesh, "--quiet", "--out-map", str(out_map), "--report", str(out_report)]
    for name, value in SMALL.items():
        args += ["--set", f"{name}={value}"]
    subprocess.run(args, check=True)
    cli_report = json.loads(out_report.read_text())
    assert sorted(cli_report) == sorted(report)
    for key in ("options", "counts", "thresholds", "pairs", "stationary", "voted_pairs", "path"):
        assert cli_report[key] == report[key], key
    # The same pipeline: the same map, vertex for vertex.
    cli_map = np.loadtxt(out_map, dtype=np.int64)
    assert np.array_equal(cli_map, result.vertex_map)


def test_progress_reports_every_stage(detected):
    result, stages = detected
    assert stages[:2] == ["prepare", "basis"] and "convert_map" in stages
    assert [name for name, _ in result.timings][-1] == "total"


def test_a_failing_progress_callback_stops_the_run(animal):
    def stop(stage, seconds):
        if stage == "basis":
            raise KeyError("stop here")
    with pytest.raises(KeyError, match="stop here"):
        pcofm.detect_symmetry(animal["V"], animal["F"], options=SMALL, progress=stop)


def test_prepared_shape_reruns_later_stages(animal, detected):
    result, _ = detected
    shape = pcofm.prepare_shape(animal["V"], animal["F"], SMALL)
    assert shape.basis.k == 60 and shape.hks.shape == (len(animal["V"]), 10)
    again = pcofm.detect_symmetry(shape, options=SMALL)
    assert np.array_equal(again.vertex_map, result.vertex_map)
    # Options as keywords and dotted names are the same thing as a dict.
    no_vote = pcofm.detect_symmetry(shape, options=SMALL, use_voting=False)
    assert len(no_vote.voted_pairs) == 0
    assert no_vote.report["options"]["use_voting"] is False


def test_options_helpers():
    names = [o["name"] for o in pcofm.list_options()]
    assert "basis.k" in names and "voting.asym_factor" in names
    d = pcofm.default_options({"voting": {"asym_factor": 0.05}}, **{"basis.k": 7}, lambda_=0.01)
    assert d["voting"]["asym_factor"] == 0.05 and d["basis"]["k"] == 7 and d["lambda"] == 0.01
    assert pcofm.default_options()["basis"]["k"] == 100


def test_paper_options_are_the_papers_and_round_trip():
    paper = pcofm.paper_options()
    assert paper["pairs"]["selection"] == "union"
    assert paper["orientation_weight"] == 0
    assert paper["refine_zoomout"] is False
    assert paper["basis"]["k"] == 100
    # Every option, and accepted back as options: the same set comes out.
    assert pcofm.default_options(paper) == paper
    assert pcofm.default_options()["pairs"]["selection"] == "largest"
    ranges = {o["name"]: o["range"] for o in pcofm.list_options()}
    assert ranges["voting.vote_fraction"] == "in [0, 1]"
    with pytest.raises(pcofm.Error, match="voting.vote_fraction"):
        pcofm.default_options({"voting": {"vote_fraction": 2}})


def test_several_symmetries_of_a_table():
    """max_symmetries: a table has two mirrors (x and y); both come back, most
    confident first, and the first is the result's own map."""
    table = pcofm.make_shape("table", target_vertices=1500)
    V, F = table["V"], table["F"]
    result = pcofm.detect_symmetry(V, F, max_symmetries=3)
    found = result.symmetries
    assert len(found) == 2  # the half-turn keeps orientation: not a reflection
    assert np.array_equal(found[0]["vertex_map"], result.vertex_map)
    assert found[0]["confidence"] >= found[1]["confidence"]
    for s in found:
        assert s["reliable"] and s["orientation_reversal"] > 0.9
        assert s["functional_map"].shape == result.functional_map.shape
    x, y = table["symmetry"], table["symmetry_y"]
    close = [[fraction_close(V, F, s["vertex_map"], t) for t in (x, y)] for s in found]
    assert max(close[0][0], close[1][0]) > 0.85 and max(close[0][1], close[1][1]) > 0.85
    assert result.report["symmetries"][1]["source"] == found[1]["source"]
    # One answer by default: no list.
    assert pcofm.detect_symmetry(V, F).symmetries == []


def test_a_flat_sheet_warns_and_still_finds_its_mirror():
    """No SDF ray hits a flat sheet: the result says so in `warnings` (and the
    report in mesh.warnings), and the map is still the mirror x -> -x. The sheet:
    an ellipse with a notch at the top (so no mirror in y), cut from a grid whose
    triangulation is mirrored at x = 0."""
    n = 40
    ij = [(i, j) for i in range(-n, n + 1) for j in range(-n // 2, n // 2 + 1)
          if (i / n) ** 2 + (2 * j / n) ** 2 < 1.0 and not (abs(i) < n // 3 and j > n // 4)]
    index = {p: k for k, p in enumerate(ij)}
    V = np.array([[i / n, j / n, 0.0] for i, j in ij])
    F = []
    for (i, j), a in index.items():
        b, c, d = index.get((i + 1, j)), index.get((i, j + 1)), index.get((i + 1, j + 1))
        if i < 0 and d is not None:  # diagonal a-d left of x = 0, b-c right of it
            F += [(a, b, d)] if b is not None else []
            F += [(a, d, c)] if c is not None else []
        elif i >= 0 and b is not None and c is not None:
            F += [(a, b, c)] + ([(b, d, c)] if d is not None else [])
    result = pcofm.detect_symmetry(V, np.array(F), options=SMALL)
    assert len(result.warnings) == 1 and "sdf" in result.warnings[0]
    assert result.report["mesh"]["warnings"] == result.warnings
    assert result.repairs == []
    mirror = np.array([index[(-i, j)] for i, j in ij])
    assert np.mean(np.linalg.norm(V[result.vertex_map] - V[mirror], axis=1) < 0.06) > 0.95
    assert result.reliable
