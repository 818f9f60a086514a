#!/usr/bin/env bash
# The main job end to end on an example the project ships or generates.
set -euo pipefail
build=${1:-build}
tool="$build/apps/reebtool/reebtool"
out="$build/demo"
mkdir -p "$out"
echo "== reebtool info examples/meshes/torus.off"
"$tool" info examples/meshes/torus.off
