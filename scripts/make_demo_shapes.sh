#!/usr/bin/env bash
# Regenerates the demo meshes in examples/data from pcofm's own shape
# generators (see docs/shapes.md). Deterministic: on one build the files come
# out byte for byte the same. Usage: scripts/make_demo_shapes.sh [path/to/pcofm]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PCOFM="${1:-$ROOT/build/bin/pcofm}"
OUT="$ROOT/examples/data"
mkdir -p "$OUT"

"$PCOFM" make-shape animal --vertices 6000 --seed 0 \
  --out "$OUT/demo_animal.off" --out-map "$OUT/demo_animal.map"
"$PCOFM" make-shape animal --vertices 6000 --seed 0 \
  --bend front_left_leg:30 --bend hind_right_leg:-20 --bend tail:45 --bend neck:15 \
  --out "$OUT/demo_animal_bent.off"
"$PCOFM" make-shape humanoid --vertices 6000 --seed 0 \
  --out "$OUT/demo_humanoid.off" --out-map "$OUT/demo_humanoid.map"
"$PCOFM" make-shape humanoid --vertices 6000 --seed 0 \
  --bend left_arm:40:elbow --bend left_arm:35:shoulder \
  --bend right_leg:-35:knee --bend right_leg:25:hip --bend neck:10 \
  --out "$OUT/demo_humanoid_bent.off"
