"""The pcofm Python module for pip, built by CMake.

    python3 -m venv --system-site-packages V
    V/bin/pip install --no-build-isolation --no-index .     # or: pip wheel ... .

The extension (python/src, linked with the static C++ library) comes from a CMake build
tree: $PCOFM_BUILD_DIR if set, else build/ when it is configured with
-DPCOFM_BUILD_PYTHON=ON (scripts/test.sh makes it so), else a new tree in
build-pip/cmake (Release, no tests). `cmake --build TREE --target pcofm_python` runs in
every case; it compiles only what is out of date, so a tree scripts/test.sh has built
compiles nothing.
The interpreter must be the one the tree was configured for (the extension suffix is
checked). Dependencies: numpy (Debian python3-numpy); matplotlib for the plots.
"""
import glob
import importlib.machinery
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))
SCRATCH = os.path.join(ROOT, "build-pip")  # setuptools' own files, and a tree if none is given


def cache_value(tree, key):
    """KEY's value in TREE/CMakeCache.txt, or None."""
    try:
        with open(os.path.join(tree, "CMakeCache.txt")) as f:
            for line in f:
                name, _, rest = line.partition(":")
                if name == key and "=" in rest:
                    return rest.split("=", 1)[1].strip()
    except OSError:
        return None
    return None


def is_on(value):
    return value is not None and value.upper() in ("ON", "1", "TRUE", "YES")


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        tree = os.environ.get("PCOFM_BUILD_DIR")
        if not tree:
            default = os.path.join(ROOT, "build")
            tree = default if is_on(cache_value(default, "PCOFM_BUILD_PYTHON")) else os.path.join(
                SCRATCH, "cmake")
        tree = os.path.abspath(tree)
        if cache_value(tree, "CMAKE_HOME_DIRECTORY") is None:
            self.announce(f"pcofm: configuring {tree}", level=2)
            subprocess.check_call(["cmake", "-S", ROOT, "-B", tree, "-DCMAKE_BUILD_TYPE=Release",
                                   "-DPCOFM_BUILD_PYTHON=ON", "-DPCOFM_BUILD_TESTS=OFF",
                                   f"-DPython_EXECUTABLE={sys.executable}"])
        elif not is_on(cache_value(tree, "PCOFM_BUILD_PYTHON")):
            sys.exit(f"pcofm: {tree} is configured without -DPCOFM_BUILD_PYTHON=ON")
        jobs = os.environ.get("PCOFM_JOBS", str(os.cpu_count() or 2))
        subprocess.check_call(["cmake", "--build", tree, "--target", "pcofm_python", "-j", jobs])
        built = sorted(glob.glob(os.path.join(tree, "python", "pcofm", "_pcofm*.so")))
        suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
        match = [b for b in built if b.endswith(suffix)]
        if not match:
            sys.exit(f"pcofm: no _pcofm{suffix} in {tree}/python/pcofm (found: "
                     f"{', '.join(os.path.basename(b) for b in built) or 'none'}); the tree was "
                     f"configured for another Python than {sys.executable}")
        dest = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        shutil.copyfile(match[0], dest)


os.makedirs(SCRATCH, exist_ok=True)
setup(
    name="pcofm",
    version="0.1.0",
    description="Global intrinsic reflectional symmetry of triangle meshes "
                "(properly-constrained orthonormal functional maps)",
    packages=["pcofm"],
    package_dir={"": "python"},
    package_data={"pcofm": ["py.typed", "*.pyi"]},
    ext_modules=[Extension("pcofm._pcofm", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    install_requires=["numpy"],
    python_requires=">=3.8",
    # setuptools' own scratch space, out of the way of the CMake tree and the sources.
    options={"build": {"build_base": os.path.join(SCRATCH, "setuptools")},
             "egg_info": {"egg_base": SCRATCH}},
)
