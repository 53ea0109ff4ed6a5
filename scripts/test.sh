#!/usr/bin/env bash
# Install what is missing, build into build/, run the test suite.
# Extra arguments go to ctest (e.g. scripts/test.sh -R Laplacian).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
pcofm_install_deps
pcofm_build
cd "$PCOFM_BUILD_DIR"
ctest --output-on-failure -j "$PCOFM_JOBS" "$@"
