#!/usr/bin/env bash
# `pip install .` and `pip wheel .` into a fresh venv, then a detection with the
# installed module and no PYTHONPATH (ctest python.pip_install).
#   pip_install.sh PYTHON SOURCE_DIR BUILD_DIR WORK_DIR
# BUILD_DIR is the tree scripts/test.sh built (PCOFM_BUILD_DIR for setup.py), so the
# install compiles nothing. No network: --no-build-isolation --no-index, and the
# venv sees Debian's numpy through --system-site-packages.
set -euo pipefail
python=$1 src=$2 build=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
"$python" -m venv --system-site-packages "$work/venv"
export PCOFM_BUILD_DIR=$build
unset PYTHONPATH
"$work/venv/bin/python" -m pip install -q --no-build-isolation --no-index "$src"
"$work/venv/bin/python" -m pip wheel -q --no-build-isolation --no-index --no-deps \
  -w "$work/wheels" "$src"
ls "$work"/wheels/pcofm-*.whl >/dev/null
cd "$work"
"$work/venv/bin/python" - "$work/venv" <<'PY'
import os, sys
import numpy as np
import pcofm

venv = os.path.realpath(sys.argv[1])
where = os.path.realpath(pcofm.__file__)
assert where.startswith(venv), f"imported {where}, not the venv's copy"
here = os.path.dirname(where)
for f in ("__init__.pyi", "_pcofm.pyi", "py.typed"):
    assert os.path.exists(os.path.join(here, f)), f"{f} not installed"
shape = pcofm.make_shape("animal", target_vertices=1500)
r = pcofm.detect_symmetry(shape["V"], shape["F"], **{"basis.k": 30})
agree = float(np.mean(r.vertex_map == shape["symmetry"]))
print(f"installed pcofm {pcofm.__version__} at {here}: confidence {r.confidence:.2f}, "
      f"exact mirror on {agree:.2f} of the vertices")
assert r.reliable and agree > 0.5, (r.confidence, agree)
PY
