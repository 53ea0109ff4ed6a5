"""The stages on numpy arrays: mesh I/O, Laplacian, basis, descriptors,
geodesics, functional maps and the solvers."""
import threading
import time

import numpy as np
import pytest

import pcofm


def test_load_save_round_trip(tmp_path, sphere):
    V, F = sphere
    for name in ("s.off", "s.obj", "s.ply", "s.off.xz"):
        path = str(tmp_path / name)
        pcofm.save_mesh(path, V, F)
        V2, F2 = pcofm.load_mesh(path)
        assert V2.dtype == np.float64 and V2.shape == V.shape
        assert F2.dtype == np.int32 and F2.shape == F.shape
        assert np.array_equal(V2, V) and np.array_equal(F2, F)
    colors = np.random.default_rng(1).random((len(V), 3))
    pcofm.save_mesh(str(tmp_path / "c.ply"), V, F, colors=colors, binary=True)
    assert np.array_equal(pcofm.load_mesh(str(tmp_path / "c.ply"))[0], V)
    V3, F3 = pcofm.load_mesh(tmp_path / "s.obj", index_dtype="int64")  # a pathlib.Path too
    assert F3.dtype == np.int64 and np.array_equal(F3, F) and np.array_equal(V3, V)
    r = pcofm.detect_symmetry(V3, F3, **{"basis.k": 20})  # int64 faces are accepted
    assert r.vertex_map.shape == (len(V),)
    with pytest.raises(pcofm.Error, match="index_dtype"):
        pcofm.load_mesh(tmp_path / "s.obj", index_dtype="uint8")


def test_make_shape_has_exact_mirror_symmetry():
    s = pcofm.make_shape("humanoid", target_vertices=1500)
    V, T = s["V"], s["symmetry"]
    assert set(s) >= {"V", "F", "symmetry", "limbs", "limb_of_vertex", "kind"}
    assert np.array_equal(V[T], V * [-1, 1, 1])
    assert np.array_equal(T[T], np.arange(len(V)))
    assert "left_arm" in s["limbs"]
    with pytest.raises(pcofm.Error, match="kind"):
        pcofm.make_shape("dragon")
    with pytest.raises(pcofm.Error, match="no limb 'wing'"):
        pcofm.make_shape("animal", 2000, bends=[("wing", 0.3)])


def test_laplacian(sphere):
    V, F = sphere
    W, M = pcofm.laplacian(V, F)
    import scipy.sparse
    assert scipy.sparse.issparse(W) and W.shape == (len(V), len(V))
    assert abs(W - W.T).max() < 1e-12
    assert np.abs(W @ np.ones(len(V))).max() < 1e-10
    assert M.shape == (len(V),) and abs(M.sum() - pcofm.surface_area(V, F)) < 1e-12
    (rows, cols, values, n), _ = pcofm.laplacian(V, F, sparse=False)
    assert n == len(V) and len(rows) == len(cols) == len(values) == W.nnz


def test_eigenbasis_and_descriptors(sphere):
    V, F = sphere
    basis = pcofm.eigenbasis(V, F, k=20)
    evals, evecs = basis
    assert evals.shape == (20,) and evecs.shape == (len(V), 20)
    _, M = pcofm.laplacian(V, F)
    assert np.allclose(basis.weights, M)
    assert np.allclose(evecs.T @ (M[:, None] * evecs), np.eye(20), atol=1e-8)
    # The unit sphere: l (l + 1) with multiplicity 2 l + 1.
    assert np.allclose(evals[1:4], 2, rtol=0.02) and np.allclose(evals[4:9], 6, rtol=0.02)
    assert np.allclose(basis.project(evecs[:, 3]), np.eye(20)[3], atol=1e-8)
    plain = pcofm.eigenbasis(V, F, k=20, normalization="none")
    assert np.allclose(plain.weights, 1)
    h = pcofm.hks(basis, num_scales=5)
    w = pcofm.wks(basis, num_energies=12)
    assert h.shape == (len(V), 5) and w.shape == (len(V), 12)
    # Normalised: mass-weighted column means are 1.
    assert np.allclose(M @ h / M.sum(), 1) and np.allclose(M @ w / M.sum(), 1)
    # From arrays, the same.
    again = pcofm.Eigenbasis(evals, evecs, basis.weights)
    assert np.array_equal(pcofm.hks(again, num_scales=5), h)


def test_descriptors_are_symmetric(animal):
    V, F, T = animal["V"], animal["F"], animal["symmetry"]
    P = np.random.default_rng(0).permutation(len(V))  # a map that is not a symmetry
    basis = pcofm.eigenbasis(V, F, k=30)
    h = pcofm.hks(basis)
    assert np.abs(h[T] - h).mean() < 0.02 * np.abs(h).mean()   # measured 0.006
    assert np.abs(h[P] - h).mean() > 0.5 * np.abs(h).mean()    # measured 0.94
    a = pcofm.agd(V, F, num_sources=40)
    assert a["agd"].max() == 1.0 and len(a["sources"]) == 40
    assert a["source_distances"].shape == (len(V), 40)
    assert np.abs(a["agd"][T] - a["agd"]).mean() < 0.02         # measured 0.009
    assert np.abs(a["agd"][P] - a["agd"]).mean() > 0.08         # measured 0.13
    s = pcofm.sdf(V, F)
    assert s.shape == (len(V),) and s.max() == 1.0


def test_geodesics(sphere):
    V, F = sphere
    d_heat = pcofm.geodesic_distance(V, F, [0])
    d_dijkstra = pcofm.geodesic_distance(V, F, [0], method="dijkstra")
    exact = np.arccos(np.clip(V @ V[0] / np.linalg.norm(V, axis=1), -1, 1))
    assert np.abs(d_heat - exact).max() < 0.05 * np.pi
    # Edge paths are never shorter than the polyhedral geodesic, itself a little
    # shorter than the great circle on the sphere the vertices lie on.
    assert np.all(d_dijkstra >= 0.98 * exact) and np.abs(d_dijkstra - exact).max() > 0.01
    both = pcofm.geodesic_distance(V, F, [0, 5], per_source=True)
    assert both.shape == (len(V), 2)
    # One heat solve from both sources is close to (not exactly) the nearer one's distance.
    gap = np.abs(pcofm.geodesic_distance(V, F, [0, 5]) - both.min(axis=1))
    assert gap.mean() < 0.06 and gap.max() < 0.2     # measured 0.039, 0.127 (of pi)
    heat = pcofm.HeatGeodesics(V, F)
    assert np.allclose(heat.distance([0]), d_heat)
    assert np.allclose(heat.distance_matrix([0, 5]), both)


def true_map(animal, k=30):
    V, F, T = animal["V"], animal["F"], animal["symmetry"]
    basis = pcofm.eigenbasis(V, F, k=k)
    C = pcofm.pointwise_to_functional(T, basis.eigenvectors, basis.weights)
    return basis, C


def test_functional_map_round_trip(animal):
    basis, C = true_map(animal)
    T = animal["symmetry"]
    assert C.shape == (30, 30)
    assert pcofm.orthogonality_error(C) < 0.3
    back = pcofm.functional_to_pointwise(pcofm.project_to_orthogonal(C), basis.eigenvectors)
    assert np.mean(back == T) > 0.5


@pytest.mark.parametrize("noise", [0.0, 1e-5])
@pytest.mark.parametrize("solver", ["riemannian-trust-region", "ceres-lbfgs", "wen-yin", "ls",
                                    "ceres-trust-region"])
def test_optimize_map_recovers_the_true_map(animal, solver, noise):
    # noise = 0: the default start is already the optimum (to round-off), and the
    # relative gradient must still read as converged; noise > 0: the solvers must work.
    basis, C = true_map(animal, k=12)
    C = pcofm.project_to_orthogonal(C)
    rng = np.random.default_rng(2)
    A = rng.standard_normal((12, 40))
    B = C @ A + noise * rng.standard_normal((12, 40))
    evals = basis.eigenvalues / basis.eigenvalues.max()
    C_hat, stats = pcofm.optimize_map(A, B, evals, laplacian_weight=0.0, solver=solver)
    assert stats["solver"] == solver
    assert np.abs(C_hat - C).max() < 1e-4, stats
    assert stats["objective"] < 1e-6
    assert stats["converged"], stats["termination"]
    if solver != "ls":
        assert stats["orthogonality_error"] < 1e-8
        # Near f ~ 4e-8 the folded form (constants ~ 1e3) rounds at 1e-13: a line search
        # can stop on its step test before the gradient one; the Hessian solvers cannot.
        line_search_floor = solver == "ceres-lbfgs" and stats["termination"].startswith("step")
        assert stats["gradient_norm"] <= (1e-2 if line_search_floor else 1e-6), stats
    else:
        assert np.isnan(stats["gradient_norm"])  # not on O(k)
    if solver == "riemannian-trust-region":
        assert stats["gradient_norm"] <= 1e-8
        assert stats["termination"] == "gradient tolerance"
        if noise > 0:
            assert stats["hessian_products"] >= stats["inner_iterations"] > 0
    assert [t["name"] for t in stats["breakdown"]] == ["descriptors", "laplacian"]


def test_problem_terms_and_weights(animal):
    basis, C = true_map(animal, k=10)
    p = pcofm.FunctionalMapProblem(10)
    A = np.random.default_rng(3).standard_normal((10, 15))
    p.add_descriptor_term("d", A, A)
    p.add_laplacian_commutativity("lap", basis.eigenvalues, 0.5)
    assert p.term_names == ["d", "lap"] and p.weight("lap") == 0.5
    f, g = p.evaluate(np.eye(10))
    assert f == pytest.approx(0) and g.shape == (10, 10)
    p.set_weight("lap", 0.0)
    p.remove_term("d")
    assert p.term_names == ["lap"]
    C1, stats = p.solve(solver="ir", basis=basis, start=pcofm.project_to_orthogonal(C))
    assert stats["solver"] == "ir" and C1.shape == (10, 10)


def test_long_calls_release_the_gil(animal):
    V, F = animal["V"], animal["F"]
    done = []
    t = threading.Thread(target=lambda: done.append(pcofm.eigenbasis(V, F, k=60)))
    start = time.perf_counter()
    t.start()
    count = 0
    while t.is_alive():
        count += 1
    elapsed = time.perf_counter() - start
    t.join()
    assert done and done[0].k == 60
    # With the GIL held by the solve, this loop would not have run meanwhile.
    assert elapsed < 0.05 or count > 1000 * elapsed, (count, elapsed)


@pytest.mark.parametrize("method", ["zoomout", "icp"])
def test_refine_improves_a_damaged_map(animal, method):
    V, F, T = animal["V"], animal["F"], animal["symmetry"]
    basis = pcofm.eigenbasis(V, F, k=40)
    eps = np.sqrt(pcofm.surface_area(V, F) / (20 * np.pi))  # the benchmark's threshold

    def rate(T_map):  # fraction of vertices sent within eps of their true mirror
        return np.mean(np.linalg.norm(V[T_map] - V[T], axis=1) < eps)

    # The true map at k = 10, rotated away from it: half of the vertices end up far.
    C_true = pcofm.pointwise_to_functional(T, basis.eigenvectors, basis.weights, k=10)
    noise = np.random.default_rng(0).standard_normal((10, 10))
    C0 = pcofm.project_to_orthogonal(C_true + 0.5 * noise)
    start = rate(pcofm.functional_to_pointwise(C0, basis.eigenvectors[:, :10]))
    C, T_hat = pcofm.refine(V, F, C0, method=method, basis=basis, step=5)
    assert C.shape == ((40, 40) if method == "zoomout" else (10, 10))
    assert T_hat.shape == T.shape and T_hat.dtype == np.int32
    # Measured: 0.49 -> 0.88 (zoomout to k = 40), 0.65 (icp at k = 10).
    assert start < 0.6
    assert rate(T_hat) > start + 0.12, (start, rate(T_hat))
    if method == "zoomout":
        assert rate(T_hat) > 0.8, (start, rate(T_hat))
    if method == "icp":
        assert pcofm.orthogonality_error(C) < 1e-8


def test_refine_rejects_bad_arguments(animal):
    V, F = animal["V"], animal["F"]
    basis = pcofm.eigenbasis(V, F, k=20)
    with pytest.raises(pcofm.Error, match="method"):
        pcofm.refine(V, F, np.eye(10), method="magic", basis=basis)
    with pytest.raises(pcofm.Error, match="square"):
        pcofm.refine(V, F, np.ones((10, 12)), basis=basis)
    with pytest.raises(pcofm.Error, match="k: must be between"):
        pcofm.refine(V, F, np.eye(10), basis=basis, k=30)
