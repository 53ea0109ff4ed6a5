# Sourced by scripts/demo.sh and scripts/test.sh: dependencies and the build.
# Usage: source scripts/common.sh; pcofm_install_deps; pcofm_build [extra cmake args]

PCOFM_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PCOFM_BUILD_DIR="${PCOFM_BUILD_DIR:-$PCOFM_ROOT/build}"
PCOFM_JOBS="${PCOFM_JOBS:-$(nproc 2>/dev/null || echo 2)}"

# Debian 12 packages the build needs. Installed only when missing.
PCOFM_PACKAGES=(
  build-essential cmake pkg-config xz-utils
  libeigen3-dev libspectra-dev libceres-dev libgoogle-glog-dev libgflags-dev
  libcgal-dev libopenblas-dev libsuitesparse-dev libnanoflann-dev liblzma-dev nlohmann-json3-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-scipy
  python3-venv python3-pip python3-setuptools python3-wheel python3-distributed
)

pcofm_install_deps() {
  local missing=()
  local p
  for p in "${PCOFM_PACKAGES[@]}" "$@"; do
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
  # The Python module and its tests are part of CI (-DPCOFM_BUILD_PYTHON=OFF to skip).
  cmake -S "$PCOFM_ROOT" -B "$PCOFM_BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DPCOFM_BUILD_PYTHON=ON "$@" >/dev/null
}

# Everything (scripts/test.sh), or the given targets only: `pcofm_build_targets
# pcofm_cli` is what scripts/demo.sh needs (the library and the CLI; no tests, no
# Python module). Both use the same tree and cache, so test.sh after demo.sh only
# builds the rest.
pcofm_build() {
  pcofm_configure "$@"
  cmake --build "$PCOFM_BUILD_DIR" -j "$PCOFM_JOBS"
}

pcofm_build_targets() {
  pcofm_configure
  local t
  for t in "$@"; do cmake --build "$PCOFM_BUILD_DIR" -j "$PCOFM_JOBS" --target "$t"; done
}
