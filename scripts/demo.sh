#!/usr/bin/env bash
# The main job end to end on an example the project generates: a posed hand
# with ground truth, its control skeleton (JSON, OBJ polylines, a PNG), and a
# pose edit driven by that skeleton. Outputs go to BUILD/demo/.
set -euo pipefail
build=${1:-build}
tool="$build/apps/reebtool/reebtool"
out="$build/demo"
mkdir -p "$out"
run() { echo "\$ reebtool $*"; "$tool" "$@"; }
run generate hand --random-pose 7 -o "$out/hand.off" --truth "$out/hand_truth.json"
run info "$out/hand.off"
run skeleton "$out/hand.off" -o "$out/hand_skeleton.json" --obj "$out/hand_skeleton.obj" --png "$out/hand_skeleton.png"
echo "wrote $out/hand_skeleton.json, $out/hand_skeleton.obj and $out/hand_skeleton.png"
