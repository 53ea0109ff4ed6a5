"""pcofm: the global intrinsic reflectional symmetry of a triangle mesh.

Properly-constrained orthonormal functional maps (the paper's Algorithm 1),
from Python, on numpy arrays::

    import pcofm
    V, F = pcofm.load_mesh("cat0.off")            # float64 #V x 3, int32 #F x 3
    result = pcofm.detect_symmetry(V, F, **{"basis.k": 60})
    T = result.vertex_map                           # T[v] = the mirror vertex of v
    C = result.functional_map                       # k x k, orthonormal
    result.report                                   # dict, as `pcofm detect --report`

Options are the dotted names of ``pcofm detect --list-options`` (see
:func:`list_options`), given as keywords (``**{"voting.asym_factor": 0.05}``;
names without a dot also work as plain keywords: ``lambda_=0.01`` for
``lambda``) or as a dict, nested or flat (``options={"basis": {"k": 60}}``).

The stages are callable one by one: :func:`laplacian`, :func:`eigenbasis`,
:func:`hks`, :func:`wks`, :func:`agd`, :func:`sdf`, :func:`geodesic_distance`
(and :class:`HeatGeodesics`), :class:`FunctionalMapProblem` and
:func:`optimize_map`, :func:`functional_to_pointwise`.

Errors: a bad argument, file or option raises :class:`pcofm.Error` (a
ValueError) with the library's message "subject: problem"; ``e.subject`` and
``e.problem`` hold the two parts. Arrays are checked (shape, dtype, NaN,
index range) before the C++ code sees them. Long calls release the GIL.
"""

import json as _json
import math as _math
import numbers as _numbers

from ._pcofm import (  # noqa: F401
    Eigenbasis,
    Error,
    FunctionalMapProblem,
    HeatGeodesics,
    PreparedShape,
    SymmetryResult,
    cotangent_stiffness_triplets,
    functional_to_pointwise,
    geodesic_distance,
    list_options,
    lumped_mass,
    orthogonality_error,
    pointwise_to_functional,
    project_to_orthogonal,
    save_mesh,
    shape_kinds,
    solver_names,
    surface_area,
    symmetry_colors,
)
from . import _pcofm

__version__ = "0.1.0"

__all__ = [
    "Eigenbasis", "Error", "FunctionalMapProblem", "HeatGeodesics", "PreparedShape",
    "SymmetryResult", "agd", "cotangent_stiffness_triplets", "default_options",
    "detect_symmetry", "eigenbasis", "functional_to_pointwise", "geodesic_distance", "hks",
    "laplacian", "list_options", "load_mesh", "lumped_mass", "make_shape", "optimize_map",
    "orthogonality_error", "paper_options", "pointwise_to_functional", "prepare_shape", "project_to_orthogonal",
    "refine", "save_mesh", "sdf", "shape_kinds", "solver_names", "surface_area", "symmetry_colors",
    "wks",
]


def _error(subject, problem):
    """pcofm.Error("subject: problem"), as the C++ side raises it."""
    e = Error(f"{subject}: {problem}")
    e.subject, e.problem = subject, problem
    return e


def _plain(value, name):
    """A JSON-able copy of an option value (numpy scalars become Python ones)."""
    if isinstance(value, dict):
        return {str(k): _plain(v, f"{name}.{k}" if name else str(k)) for k, v in value.items()}
    if isinstance(value, (bool, str)) or value is None:
        return value
    if hasattr(value, "item") and getattr(value, "ndim", 0) == 0:
        value = value.item()
    if isinstance(value, bool):
        return value
    if isinstance(value, _numbers.Integral):
        return int(value)
    if isinstance(value, _numbers.Real):
        if not _math.isfinite(value):
            raise _error(name, f"expected a finite number, got {value}")
        return float(value)
    raise _error(name, "expected a number, a bool, a string or a dict, got "
                 + type(value).__name__)


def _options_text(options=None, keywords=None, prefix=""):
    """JSON text for the C++ side: `options` (dict, nested or flat) then keywords.

    A keyword ending in "_" drops it ("lambda_" -> "lambda"), so that Python
    keywords can be used. `prefix` ("basis") nests the keywords under it.
    """
    merged = {}
    if options is not None:
        if not isinstance(options, dict):
            raise _error("options", "expected a dict, got " + type(options).__name__)
        merged.update(_plain(options, ""))
    for key, value in (keywords or {}).items():
        name = key[:-1] if key.endswith("_") else key
        if prefix:
            name = prefix + "." + name
        merged[name] = _plain(value, name)
    return _json.dumps(merged)


def default_options(options=None, **keywords):
    """Every option as a nested dict: the defaults with `options` / keywords applied."""
    return _json.loads(_pcofm._options_json(_options_text(options, keywords)))


def paper_options():
    """Algorithm 1 as published (DetectOptions::Paper()), as a nested dict of every
    option: ``detect_symmetry(V, F, options=pcofm.paper_options())``."""
    return _json.loads(_pcofm._paper_options_json())


def load_mesh(path, format="auto", index_dtype="int32"):
    """Reads a mesh file (.off, .obj, .ply, .stl, optionally .xz) as (V, F).

    V: float64 #V x 3; F: #F x 3 of index_dtype, "int32" (default) or "int64"
    (what trimesh, libigl and scipy index arrays use). format: "auto" (by the
    extension), "off", "obj", "ply" or "stl".
    """
    if index_dtype not in ("int32", "int64"):
        raise _error("index_dtype", f"expected 'int32' or 'int64', got '{index_dtype}'")
    V, F = _pcofm.load_mesh(str(path), format)
    return V, (F.astype("int64") if index_dtype == "int64" else F)


def make_shape(kind="animal", target_vertices=6000, seed=0, bends=None):
    """A generated demo shape (shapes.h) with its known mirror map.

    kind: one of shape_kinds() ("animal", "humanoid", "vase", "blob", "table",
    "sphere"). bends: optional [(limb, angle_radians), ...] applied by
    BendNearIsometric (limb names in the result's "limbs"), which keeps the
    intrinsic symmetry but breaks the extrinsic one.
    Returns a dict: V, F, symmetry (#V int32, empty if none), symmetry_y,
    limbs, limb_of_vertex, kind.
    """
    if bends:
        return _pcofm.bend_shape(kind, int(target_vertices), int(seed),
                                 [(str(limb), float(angle)) for limb, angle in bends])
    return _pcofm.make_shape(kind, int(target_vertices), int(seed))


def laplacian(V, F, sparse=None):
    """The cotangent stiffness W (#V x #V) and lumped mass M (#V) of a mesh.

    sparse=None: W as a scipy.sparse.csr_matrix if scipy is installed, else as
    triplets (rows, cols, values, n); sparse=True requires scipy; sparse=False
    always gives the triplets (from which scipy.sparse.coo_matrix((values,
    (rows, cols)), shape=(n, n)) builds it). W is symmetric positive
    semi-definite with W 1 = 0; the eigenproblem is W phi = lambda M phi.
    """
    rows, cols, values, n = cotangent_stiffness_triplets(V, F)
    M = lumped_mass(V, F)
    if sparse is False:
        return (rows, cols, values, n), M
    try:
        import scipy.sparse as _sp
    except ImportError:
        if sparse:
            raise
        return (rows, cols, values, n), M
    return _sp.csr_matrix((values, (rows, cols)), shape=(n, n)), M


def eigenbasis(V, F, k=100, **options):
    """The first k Laplace-Beltrami eigenpairs, an :class:`Eigenbasis`.

    ``evals, evecs = pcofm.eigenbasis(V, F, k=60)`` unpacks it; ``.weights`` is
    the inner product (the lumped mass, or ones with normalization="none"):
    evecs.T @ diag(weights) @ evecs = I. Other keywords are the "basis.*"
    options: normalization ("mass" | "none"), solver ("cholmod" | "ldlt" |
    "sparselu"), ncv, tolerance.
    """
    return _pcofm._eigenbasis(V, F, _options_text(None, dict(k=k, **options), "basis"))


def hks(basis, num_scales=10, normalize=True):
    """Heat kernel signature, #V x num_scales, of an :class:`Eigenbasis`."""
    return _pcofm._hks(basis, _options_text(None, {"num_scales": num_scales}, "hks"), normalize)


def wks(basis, num_energies=100, variance=6.0, normalize=True):
    """Wave kernel signature, #V x num_energies, of an :class:`Eigenbasis`."""
    return _pcofm._wks(basis, _options_text(
        None, {"num_energies": num_energies, "variance": variance}, "wks"), normalize)


def agd(V, F, num_sources=150, method="dijkstra", normalize=True):
    """Average geodesic distance from `num_sources` farthest-point samples.

    Returns a dict: agd (#V, max 1 if normalize), sources, source_distances
    (#V x num_sources float32), max_geodesic_distance.
    """
    return _pcofm._agd(V, F, _options_text(
        None, {"num_sources": num_sources, "method": method}, "agd"), normalize)


def sdf(V, F, **options):
    """Shape diameter function per vertex, in [0, 1]; keywords: the "sdf.*" options."""
    return _pcofm._sdf(V, F, _options_text(None, options, "sdf"))


def prepare_shape(V, F, options=None, **keywords):
    """The first stages of detect_symmetry (clean-up, basis, descriptors): a
    :class:`PreparedShape` that detect_symmetry(shape, ...) reuses."""
    return _pcofm._prepare_shape(V, F, _options_text(options, keywords))


def detect_symmetry(V, F=None, options=None, progress=None, input_path="", **keywords):
    """Algorithm 1 end to end: the mesh's intrinsic reflectional symmetry.

    V, F: #V x 3 float, #F x 3 int arrays; or V a :class:`PreparedShape` (and
    F None) to rerun only the later stages. options: dict of options (nested
    or flat dotted names); keywords: more options (``**{"basis.k": 60}``,
    ``lambda_=0.01``), applied after `options`. progress: optional
    callable(stage, seconds) called after every stage (with the GIL; raising
    in it stops the run). input_path: the file name the report shows.

    Returns a :class:`SymmetryResult`: vertex_map, functional_map (C2), C1,
    pairs, stationary, voted_pairs, invariant_set, confidence, reliable, path,
    timings, report (dict); with ``max_symmetries=N`` (N > 1) also symmetries:
    up to N distinct reflections, most confident first (dicts with vertex_map,
    functional_map, confidence, ...).
    """
    text = _options_text(options, keywords)
    if isinstance(V, PreparedShape):
        if F is not None:
            raise _error("F", "must be None when V is a PreparedShape")
        return _pcofm._detect_symmetry_prepared(V, text, progress)
    if F is None:
        raise _error("F", "the faces are required")
    return _pcofm._detect_symmetry(V, F, text, progress, str(input_path))


def optimize_map(A, B, eigenvalues, descriptor_weight=1.0, laplacian_weight=0.1,
                 regions=None, region_weight=1.0, solver="riemannian-trust-region",
                 **solve_options):
    """Solves Eq. 6, min ||C A - B||^2 + lambda ||C R - R C||^2 s.t. C^T C = I.

    A, B: k x q coefficient columns (C A ~ B); eigenvalues: k (R = diag; the
    pipeline uses eigenvalues / max(eigenvalues)); laplacian_weight: lambda;
    regions: optional (A_r, B_r) pair for a second, "region" term with
    region_weight. solver: one of solver_names(). solve_options: those of
    FunctionalMapProblem.solve (start, basis, determinant, max_iterations,
    gradient_tolerance, function_tolerance, parameter_tolerance, max_seconds,
    retraction, zoomout_start_k, zoomout_step, icp_iterations, num_samples).

    Returns (C, stats): C k x k; stats a dict with objective,
    orthogonality_error, determinant, iterations, seconds, termination,
    converged, gradient_norm (the relative Riemannian gradient at C; NaN for
    ls, ir and zoomout), solver and the per-term breakdown.
    """
    import numpy as _np
    a = _np.asarray(A)
    if a.ndim != 2:
        raise _error("A", f"expected a 2-D array of shape (k, q), got shape {a.shape}")
    problem = FunctionalMapProblem(a.shape[0])
    problem.add_descriptor_term("descriptors", A, B, descriptor_weight)
    if regions is not None:
        if len(regions) != 2:
            raise _error("regions", "expected a pair (A_r, B_r)")
        problem.add_region_term("regions", regions[0], regions[1], region_weight)
    problem.add_laplacian_commutativity("laplacian", eigenvalues, laplacian_weight)
    return problem.solve(solver=solver, **solve_options)


def refine(V, F, C, method="zoomout", k=None, basis=None, step=1, iterations=10):
    """Refines a functional self-map C (k0 x k0) of the mesh (V, F) the user already has.

    method="zoomout" (Melzi et al. 2019): from k0 up to k (default: the basis size,
    100 if the basis is computed here) in steps of `step`, the pointwise map of C_k,
    then C_{k+step} from it; returns a k x k map. method="icp" (Ovsjanikov et al.
    2012): `iterations` rounds of pointwise map, then the nearest orthogonal matrix
    of the map it induces, at the size of C. basis: an :class:`Eigenbasis` of (V, F)
    to reuse (else eigenbasis(V, F, k)). C's convention is the library's
    (functional_map.h): C takes the coefficients of f to those of f o T^-1.

    Returns (C, T): the refined functional map and its vertex map (#V, int32).
    """
    import numpy as _np
    C = _np.asarray(C, dtype=_np.float64)
    if C.ndim != 2 or C.shape[0] != C.shape[1] or C.shape[0] < 1:
        raise _error("C", f"expected a square matrix, got shape {C.shape}")
    if not _np.all(_np.isfinite(C)):
        raise _error("C", "has non-finite entries")
    if method not in ("zoomout", "icp"):
        raise _error("method", f"expected 'zoomout' or 'icp', got '{method}'")
    if int(step) < 1:
        raise _error("step", "must be at least 1")
    k0 = C.shape[0]
    if basis is None:
        basis = eigenbasis(V, F, k=int(k) if k is not None else max(100, k0))
    phi, w = basis.eigenvectors, basis.weights
    if phi.shape[0] != _np.asarray(V).shape[0]:
        raise _error("basis", f"has {phi.shape[0]} vertices, the mesh {_np.asarray(V).shape[0]}")
    k_end = basis.k if k is None else int(k)
    if k_end > basis.k or k_end < k0:
        raise _error("k", f"must be between C's size {k0} and the basis size {basis.k}, got {k_end}")
    if method == "zoomout":
        while C.shape[0] < k_end:
            T = functional_to_pointwise(C, phi[:, :C.shape[0]])
            C = pointwise_to_functional(T, phi, w, k=min(C.shape[0] + int(step), k_end))
    else:
        for _ in range(int(iterations)):
            T = functional_to_pointwise(C, phi[:, :k0])
            C = project_to_orthogonal(pointwise_to_functional(T, phi, w, k=k0))
    return C, functional_to_pointwise(C, phi[:, :C.shape[0]])
