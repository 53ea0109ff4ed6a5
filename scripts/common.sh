# Sourced by scripts/demo.sh and scripts/test.sh: dependencies and the build.
# Usage: source scripts/common.sh; pcofm_install_deps; pcofm_build [extra cmake args]

PCOFM_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PCOFM_BUILD_DIR="${PCOFM_BUILD_DIR:-$PCOFM_ROOT/build}"
PCOFM_JOBS="${PCOFM_JOBS:-$(nproc 2>/dev/null || echo 2)}"

# Debian 12 packages: what the library and the CLI need (scripts/demo.sh installs
# only these), then what the tests, benchmarks and the Python module add
# (scripts/test.sh). Installed only when missing.
PCOFM_BUILD_PACKAGES=(
  build-essential cmake pkg-config xz-utils
  libeigen3-dev libspectra-dev libceres-dev libgoogle-glog-dev libgflags-dev
  libcgal-dev libopenblas-dev libsuitesparse-dev libnanoflann-dev liblzma-dev nlohmann-json3-dev libyaml-cpp-dev
)
PCOFM_TEST_PACKAGES=(
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-scipy
  python3-venv python3-pip python3-setuptools python3-wheel python3-distributed
)
PCOFM_PACKAGES=("${PCOFM_BUILD_PACKAGES[@]}" "${PCOFM_TEST_PACKAGES[@]}")

# pcofm_install_deps [--build-only] [PACKAGE...]: everything (or only the build's
# packages), plus the packages named.
pcofm_install_deps() {
  local missing=()
  local p
  local wanted=("${PCOFM_PACKAGES[@]}")
  if [[ "${1:-}" == --build-only ]]; then
    wanted=("${PCOFM_BUILD_PACKAGES[@]}")
    shift
  fi
  for p in "${wanted[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "pcofm: installing missing packages: ${missing[*]}" >&2
    local sudo=""
    [[ $(id -u) -ne 0 ]] && sudo="sudo"
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq >&2
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      "${missing[@]}" >&2
  fi
}

pcofm_configure() {
  cmake -S "$PCOFM_ROOT" -B "$PCOFM_BUILD_DIR" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
}

# Everything (scripts/test.sh: the tests and the Python module are part of CI), or
# the given targets only: `pcofm_build_targets pcofm_cli` is what scripts/demo.sh
# needs (the library and the CLI; a new tree is configured without the tests and the
# module, whose packages demo.sh does not install; an existing tree keeps its
# options). A new tree for the demo also leaves out the shape generators' mesher
# (PCOFM_WITH_MESHER, CGAL Mesh_3: ~100 s of one core, and the demo ships its shape).
# Both use the same tree and cache: the options change no compile flag, so test.sh
# after demo.sh only builds the rest.
pcofm_build() {
  pcofm_configure -DPCOFM_WITH_MESHER=ON -DPCOFM_BUILD_TESTS=ON -DPCOFM_BUILD_PYTHON=ON "$@"
  cmake --build "$PCOFM_BUILD_DIR" -j "$PCOFM_JOBS"
}

pcofm_build_targets() {
  if [[ -f "$PCOFM_BUILD_DIR/CMakeCache.txt" ]]; then
    pcofm_configure
  else
    pcofm_configure -DPCOFM_BUILD_TESTS=OFF -DPCOFM_BUILD_PYTHON=OFF -DPCOFM_WITH_MESHER=OFF
  fi
  local t
  for t in "$@"; do cmake --build "$PCOFM_BUILD_DIR" -j "$PCOFM_JOBS" --target "$t"; done
}
