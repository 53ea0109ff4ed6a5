"""The type stubs shipped with the package (python/pcofm/*.pyi) match the module."""
import ast
import importlib.util
import os

import pcofm

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.join(HERE, "..", "pcofm")
ROOT = os.path.join(HERE, "..", "..")


def declared(path):
    tree = ast.parse(open(path).read())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.ImportFrom):
            names.update(a.asname or a.name for a in node.names)
        elif isinstance(node, (ast.AnnAssign, ast.Assign)):
            targets = [node.target] if isinstance(node, ast.AnnAssign) else node.targets
            names.update(t.id for t in targets if isinstance(t, ast.Name))
    return names


def test_package_stub_declares_every_public_name():
    names = declared(os.path.join(SRC, "__init__.pyi"))
    missing = sorted(set(pcofm.__all__) - names)
    assert not missing, f"__init__.pyi lacks {missing}"


def test_extension_stub_is_what_the_generator_makes_of_the_module():
    spec = importlib.util.spec_from_file_location(
        "make_python_stubs", os.path.join(ROOT, "scripts", "make_python_stubs.py"))
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    expected = gen.generate(pcofm._pcofm)
    with open(os.path.join(SRC, "_pcofm.pyi")) as f:
        assert f.read() == expected, "stale: run PYTHONPATH=build/python scripts/make_python_stubs.py"
    ast.parse(expected)
    for name in dir(pcofm._pcofm):
        if not name.startswith("_"):
            assert f"def {name}(" in expected or f"class {name}" in expected, name
