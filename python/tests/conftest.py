"""Shared fixtures: small generated meshes (pcofm.make_shape) and the CLI."""
import os
import shutil

import numpy as np
import pytest

import pcofm

# The options the C++ pipeline tests use on ~2000-vertex shapes (fast).
SMALL = {"basis.k": 60, "agd.num_sources": 80, "zoomout_start_k": 20}


@pytest.fixture(scope="session")
def sphere():
    s = pcofm.make_shape("sphere", target_vertices=1000)
    return s["V"], s["F"]


@pytest.fixture(scope="session")
def animal():
    """A mirror-built animal, bent near-isometrically: its intrinsic symmetry
    is shape["symmetry"], its extrinsic mirror is broken."""
    return pcofm.make_shape("animal", target_vertices=2000,
                            bends=[("front_left_leg", 0.5), ("tail", 0.6), ("neck", 0.3)])


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("PCOFM_CLI") or shutil.which("pcofm")
    if not path or not os.path.exists(path):
        pytest.skip("the pcofm CLI is not built (set PCOFM_CLI)")
    return path


def fraction_close(V, F, T, truth, tol=0.05, samples=300):
    """Fraction of sampled vertices v with d_g(T[v], truth[v]) < tol x diameter."""
    n = len(V)
    rng = np.random.default_rng(0)
    vs = rng.choice(n, size=min(samples, n), replace=False)
    heat = pcofm.HeatGeodesics(V, F)
    D = heat.distance_matrix(truth[vs])          # n x len(vs)
    diameter = D.max()
    err = D[T[vs], np.arange(len(vs))]
    return float(np.mean(err < tol * diameter))
