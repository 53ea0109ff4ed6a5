"""Bad inputs: every one raises pcofm.Error (a ValueError) with the library's
message style "subject: problem"; none crashes the interpreter."""
import subprocess

import numpy as np
import pytest

import pcofm


def test_error_is_a_value_error_with_parts(sphere):
    V, F = sphere
    with pytest.raises(pcofm.Error) as e:
        pcofm.lumped_mass(V[:, :2], F)
    assert isinstance(e.value, ValueError)
    assert e.value.subject == "V"
    assert str(e.value) == "V: " + e.value.problem


@pytest.mark.parametrize("bad, message", [
    (np.zeros((10, 2)), "V: expected shape (n, 3), got shape (10, 2)"),
    (np.zeros(30), "V: expected a 2-D array of shape (n, 3), got shape (30,)"),
    (np.zeros((2, 5, 3)), "V: expected a 2-D array of shape (n, 3), got shape (2, 5, 3)"),
    (np.zeros((10, 3), dtype=complex), "V: expected a real-valued array, got dtype complex128"),
    (np.zeros((10, 3), dtype=bool), "V: expected a real-valued array, got dtype bool"),
    (np.full((10, 3), "a"), "V: expected a real-valued array, got dtype <U1"),
    (None, "V: expected an array, got None"),
    ("not an array", "V: expected a real-valued array, got dtype <U12"),
    ([[0, 0, 0], [1, 0]], "V: expected an array, got list"),
])
def test_bad_vertices(sphere, bad, message):
    _, F = sphere
    with pytest.raises(pcofm.Error) as e:
        pcofm.lumped_mass(bad, F)
    assert str(e.value) == message


def test_non_finite_vertices(sphere):
    V, F = sphere
    for value in (np.nan, np.inf, -np.inf):
        W = V.copy()
        W[7, 1] = value
        with pytest.raises(pcofm.Error, match=r"^V: has a non-finite value at \[7, 1\]$"):
            pcofm.detect_symmetry(W, F)


def test_bad_faces(sphere):
    V, F = sphere
    n = len(V)
    G = F.astype(np.int64)
    G[5, 2] = n
    with pytest.raises(pcofm.Error) as e:
        pcofm.eigenbasis(V, G, k=10)
    assert str(e.value) == f"F: face 5 has vertex index {n}, out of range [0, {n})"
    G[5, 2] = -1
    with pytest.raises(pcofm.Error, match="out of range"):
        pcofm.detect_symmetry(V, G)
    with pytest.raises(pcofm.Error, match="expected an integer array, got dtype float64"):
        pcofm.laplacian(V, F.astype(float))
    with pytest.raises(pcofm.Error, match=r"shape \(n, 3\), got shape \(1280, 2\)"):
        pcofm.laplacian(V, F[:, :2])
    with pytest.raises(pcofm.Error, match="F: has no faces"):
        pcofm.laplacian(V, np.zeros((0, 3), dtype=np.int32))
    with pytest.raises(pcofm.Error, match="a mesh needs at least 3 vertices"):
        pcofm.laplacian(V[:2], np.zeros((1, 3), dtype=np.int32))
    # Huge unsigned values wrap negative in int64 and are refused too.
    U = F.astype(np.uint64)
    U[0, 0] = np.iinfo(np.uint64).max
    with pytest.raises(pcofm.Error, match="out of range"):
        pcofm.lumped_mass(V, U)


def test_other_dtypes_are_converted(sphere):
    V, F = sphere
    M = pcofm.lumped_mass(V, F)
    assert np.allclose(pcofm.lumped_mass(V.astype(np.float32), F.astype(np.uint16)), M, rtol=1e-6)
    assert np.allclose(pcofm.lumped_mass(V.tolist(), F.tolist()), M)
    assert np.allclose(pcofm.lumped_mass(np.asfortranarray(V), F[:, :][::1]), M)
    assert np.allclose(pcofm.lumped_mass(V[::1], F.astype(np.int64)), M)


def test_bad_indices(sphere):
    V, F = sphere
    n = len(V)
    with pytest.raises(pcofm.Error) as e:
        pcofm.geodesic_distance(V, F, [0, n + 3])
    assert str(e.value) == f"sources: index {n + 3} at [1] is out of range [0, {n})"
    with pytest.raises(pcofm.Error, match="sources: expected an integer array"):
        pcofm.geodesic_distance(V, F, [0.5])
    with pytest.raises(pcofm.Error, match="sources: is empty"):
        pcofm.HeatGeodesics(V, F).distance([])
    with pytest.raises(pcofm.Error, match="method: expected one of dijkstra|heat|exact"):
        pcofm.geodesic_distance(V, F, [0], method="fast")
    with pytest.raises(pcofm.Error, match=f"T: expected {n} indices, got 3"):
        pcofm.symmetry_colors(V, F, [0, 1, 2])


def test_bad_basis_and_maps(sphere):
    V, F = sphere
    basis = pcofm.eigenbasis(V, F, k=10)
    with pytest.raises(pcofm.Error, match=r"eigenvectors: expected shape \(n, 10\)"):
        pcofm.Eigenbasis(basis.eigenvalues, basis.eigenvectors[:, :9], basis.weights)
    with pytest.raises(pcofm.Error, match="weights: expected 642 values, got 641"):
        pcofm.Eigenbasis(basis.eigenvalues, basis.eigenvectors, basis.weights[1:])
    with pytest.raises(pcofm.Error, match="eigenvalues: must be in ascending order"):
        pcofm.Eigenbasis(basis.eigenvalues[::-1], basis.eigenvectors, basis.weights)
    with pytest.raises(pcofm.Error, match="k: k must be smaller than the number of vertices"):
        pcofm.eigenbasis(V, F, k=len(V))
    with pytest.raises(pcofm.Error, match="f: expected 642 values"):
        basis.project(np.ones(5))
    with pytest.raises(pcofm.Error, match="C: has a non-finite value"):
        pcofm.functional_to_pointwise(np.full((10, 10), np.nan), basis.eigenvectors)
    p = pcofm.FunctionalMapProblem(10)
    with pytest.raises(pcofm.Error, match=r"A: expected shape \(10, n\), got shape \(9, 4\)"):
        p.add_descriptor_term("d", np.ones((9, 4)), np.ones((9, 4)))
    p.add_descriptor_term("d", np.ones((10, 4)), np.ones((10, 4)))
    with pytest.raises(pcofm.Error, match="^d: a term with this name already exists$"):
        p.add_descriptor_term("d", np.ones((10, 4)), np.ones((10, 4)))
    with pytest.raises(pcofm.Error, match="^x: no such term$"):
        p.set_weight("x", 1.0)
    with pytest.raises(pcofm.Error, match="^solver: unknown solver 'newton'"):
        p.solve(solver="newton")
    with pytest.raises(pcofm.Error, match="^basis: ir needs the eigenbasis"):
        p.solve(solver="ir")
    with pytest.raises(pcofm.Error, match=r"^start: expected shape \(10, 10\)"):
        p.solve(start=np.eye(3))


def test_options_errors_match_the_library(sphere):
    V, F = sphere
    with pytest.raises(pcofm.Error) as e:
        pcofm.detect_symmetry(V, F, **{"basis.kk": 3})
    assert str(e.value) == "basis.kk: unknown option (see pcofm detect --list-options)"
    with pytest.raises(pcofm.Error, match="^basis.k: expected an integer, got '2.5'$"):
        pcofm.detect_symmetry(V, F, options={"basis": {"k": 2.5}})
    with pytest.raises(pcofm.Error, match="^lambda: expected a finite number, got nan$"):
        pcofm.detect_symmetry(V, F, lambda_=float("nan"))
    with pytest.raises(pcofm.Error, match="^agd.method: expected one of dijkstra|heat|exact"):
        pcofm.agd(V, F, method="walk")
    with pytest.raises(pcofm.Error, match="^use_voting: expected a number, a bool"):
        pcofm.detect_symmetry(V, F, use_voting=[1])


def test_load_errors_match_the_cli(tmp_path, cli):
    missing = str(tmp_path / "missing.off")
    with pytest.raises(pcofm.Error) as e:
        pcofm.load_mesh(missing)
    run = subprocess.run([cli, "detect", missing, "--quiet"], capture_output=True, text=True)
    assert run.returncode == 1
    assert run.stderr.strip() == "pcofm: " + str(e.value)
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 9\n")
    with pytest.raises(pcofm.Error) as e:
        pcofm.load_mesh(str(bad))
    run = subprocess.run([cli, "detect", str(bad), "--quiet"], capture_output=True, text=True)
    assert run.stderr.strip() == "pcofm: " + str(e.value)
    assert e.value.subject == str(bad)


TET_V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]])
TET_F = np.array([[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]])
LINE_V = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0.0]])
LINE_F = np.array([[0, 1, 2]])


@pytest.mark.parametrize("call, message", [
    (lambda: pcofm.detect_symmetry(TET_V, TET_F), "mesh: too small: 4 vertices"),
    (lambda: pcofm.detect_symmetry(LINE_V, LINE_F), "mesh: no faces are left after clean-up"),
    (lambda: pcofm.geodesic_distance(LINE_V, LINE_F, [0]), "V: mesh has zero area"),
    (lambda: pcofm.HeatGeodesics(np.zeros((3, 3)), LINE_F), "V: mesh has no edge of positive length"),
    (lambda: pcofm.geodesic_distance(np.vstack([TET_V, [[5, 5, 5]]]), TET_F, [4]),
     "sources: vertex 4 belongs to no face"),
    (lambda: pcofm.agd(TET_V, TET_F, num_sources=10), "num_sources: source count must be between"),
    (lambda: pcofm.FunctionalMapProblem(0), "k: must be at least 1, got 0"),
    (lambda: pcofm.functional_to_pointwise(np.eye(5), np.ones((4, 3))),
     "source_basis: has 3 columns but C is 5 x 5"),
    (lambda: pcofm.optimize_map(np.ones((3, 4)), np.ones((3, 5)), np.ones(3)),
     "descriptors: B is 3 x 5 but A is 3 x 4"),
    (lambda: pcofm.optimize_map(np.ones((3, 4)), np.ones((3, 4)), np.ones(2)),
     "eigenvalues: expected 3 values, got 2"),
    (lambda: pcofm.optimize_map(np.ones((3, 4)), np.ones((3, 4)), np.ones(3), start=np.ones((3, 3))),
     "start: is not orthogonal"),
    (lambda: pcofm.save_mesh("/nonexistent/x.off", TET_V, TET_F),
     "/nonexistent/x.off: directory '/nonexistent' does not exist"),
    (lambda: pcofm.detect_symmetry(TET_V, TET_F, options=[1]), "options: expected a dict, got list"),
])
def test_degenerate_inputs_raise(call, message):
    with pytest.raises(pcofm.Error) as e:
        call()
    assert str(e.value).startswith(message)
