#!/usr/bin/env bash
# Install what is missing, build, and run pcofm on the shipped demo mesh.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
pcofm_install_deps
pcofm_build
PCOFM="$PCOFM_BUILD_DIR/bin/pcofm"
DEMO_MESH="$PCOFM_ROOT/examples/data/demo_animal.off"
"$PCOFM" info "$DEMO_MESH"
"$PCOFM" spectrum "$DEMO_MESH" --k 12
