#!/usr/bin/env bash
# Build with AddressSanitizer + UndefinedBehaviorSanitizer into build-asan/ and
# run the test suite under it. Extra arguments go to ctest, e.g.
#   scripts/sanitize.sh -R 'MeshIo|BadInput'
# PCOFM_BUILD_DIR (default build-asan) and PCOFM_JOBS are honoured; CXX picks
# the compiler (gcc by default, clang works too).
set -euo pipefail
export PCOFM_BUILD_DIR="${PCOFM_BUILD_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build-asan}"
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
pcofm_install_deps
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# RelWithDebInfo: optimised (the suite stays fast enough) with line numbers in reports.
# -g1 (line tables only) is all the reports need; full -g made the sanitized build the
# longest part of CI (one TU side by side: 199-249 s with -g, 136 s with -g1, loaded machine).
cmake -S "$PCOFM_ROOT" -B "$PCOFM_BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPCOFM_SANITIZE=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" "${launcher[@]}" >/dev/null
cmake --build "$PCOFM_BUILD_DIR" -j "$PCOFM_JOBS"
# Any report fails the test that triggered it.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
cd "$PCOFM_BUILD_DIR"
ctest --output-on-failure -j "$PCOFM_JOBS" "$@"
