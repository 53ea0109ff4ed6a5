#!/usr/bin/env bash
# The generated many-extremity shapes in bent poses: for each kind and pose, make
# the shape with its true mirror map, detect, and score the map against the truth
# (pcofm evaluate --truth: 200 farthest-point pairs, eps = sqrt(area / (20 pi))).
# Usage: [VERTICES=N] [DETECT_ARGS="--set ..."] scripts/bench_generated.sh [PCOFM_BINARY] [OUT_DIR];
# prints a Markdown table.
# The poses are fixed: limb i of pose p is bent by ((7 p + 13 i) mod 61) - 30 degrees
# at its first joint (both sides independently, so the pose is not symmetric).
set -euo pipefail
B=${1:-build/bin/pcofm}
OUT=${2:-$(mktemp -d)}
VERTICES=${VERTICES:-8000}
mkdir -p "$OUT"
declare -A LIMBS
LIMBS[insect]="front_left_leg front_right_leg middle_left_leg middle_right_leg hind_left_leg hind_right_leg left_antenna right_antenna abdomen"
LIMBS[octopus]="left_arm_1 right_arm_1 left_arm_2 right_arm_2 left_arm_3 right_arm_3 left_arm_4 right_arm_4"
echo "| kind | pose | vertices | rate | confidence | exit | seconds |"
echo "|---|---|---|---|---|---|---|"
for kind in insect octopus; do
  for pose in 1 2 3 4 5; do
    bends=()
    i=0
    for limb in ${LIMBS[$kind]}; do
      bends+=(--bend "$limb:$(( (7 * pose + 13 * i) % 61 - 30 ))")
      i=$((i + 1))
    done
    base="$OUT/$kind$pose"
    "$B" make-shape "$kind" --vertices "$VERTICES" --seed "$pose" "${bends[@]}" \
      --out "$base.off" --out-map "$base.truth" --quiet > /dev/null
    start=$(date +%s.%N)
    status=0
    "$B" detect "$base.off" --out-map "$base.map" --report "$base.json" --quiet ${DETECT_ARGS:-} || status=$?
    seconds=$(echo "$(date +%s.%N) - $start" | bc)
    rate=$("$B" evaluate "$base.off" --map "$base.map" --truth "$base.truth" --json |
      /usr/bin/python3 -c 'import json,sys; print("%.3f" % json.load(sys.stdin)["rate"])')
    conf=$(/usr/bin/python3 -c 'import json,sys; print("%.2f" % json.load(open(sys.argv[1]))["confidence"])' "$base.json")
    nv=$(head -2 "$base.off" | tail -1 | cut -d' ' -f1)
    printf "| %s | %d | %s | %s | %s | %d | %.1f |\n" "$kind" "$pose" "$nv" "$rate" "$conf" "$status" "$seconds"
  done
done
