#!/usr/bin/env bash
# Benchmarks (issue 7): per-stage times, throughput, peak memory and growth
# exponents on generated humanoids of ~10k to 4M triangles and on the real
# meshes in ../shared/data, plus the CGAL peer comparison when libcgal-dev is
# installed. Writes benchmarks/results/results.md and results.json.
#   bash scripts/bench.sh [BUILD_DIR]      (make bench)
# REEB_BENCH_QUICK=1 uses smaller sizes (for a smoke run).
set -euo pipefail
build=${1:-build}
cd "$(dirname "$0")/.."
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DREEB_BUILD_PEERS=ON >/dev/null
cmake --build "$build" -j "$(nproc)" --target reebtool bench_pipeline $(grep -q cgal_peer "$build/Makefile" 2>/dev/null && echo cgal_peer || true)
out=benchmarks/results
mkdir -p "$out" "$build/bench-meshes"
# A generated humanoid cannot go below ~41k triangles (its smallest resolution
# still separating the limbs), so the 10k point of the size series comes from
# the torus series, which covers 10k to 4M alone.
sizes=${REEB_BENCH_SIZES:-10000,50000,100000,1000000,4000000}
[ "${REEB_BENCH_QUICK:-0}" = 1 ] && sizes=10000,50000,100000
echo "== generated humanoids and tori ($sizes triangles)"
"$build/benchmarks/bench_pipeline" --generate "humanoid:${sizes#10000,}" --generate "torus:$sizes" \
  --dir "$build/bench-meshes" --json "$out/pipeline_generated.json"
real=()
if [ -d ../shared/data ]; then
  real=(../shared/data/cgal/*.off ../shared/data/psb/off/*.off ../shared/data/anim/horse-gallop/0001.obj)
  echo "== real meshes (${#real[@]})"
  "$build/benchmarks/bench_pipeline" "${real[@]}" --json "$out/pipeline_real.json"
else
  echo "== ../shared/data absent: real meshes skipped"
  echo "[]" > "$out/pipeline_real.json"
fi
python3 scripts/bench_report.py --build "$build" --out "$out"
