#!/usr/bin/env bash
# The standard citybench run: the sample scenes, the Linz tile and generated cities (one of Barcelona's
# size, ~10,000 blocks) at 1280x720, column renderer against original-mesh rasterization, with sweeps.
# Writes bench-report/ (report.md, CSV, PNG plots); about 10-15 minutes on llvmpipe with 2 cores.
#   scripts/bench.sh                 # everything
#   QUICK=1 scripts/bench.sh         # a few frames per scene, no 10,000-block city (about 6 minutes)
#   scripts/bench.sh --size 640x360  # extra arguments go to citybench (see citybench --help)
# Environment: BUILD_DIR (default build/), OUT_DIR (default bench-report/), NO_BUILD=1 to skip the build.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
out="${OUT_DIR:-$root/bench-report}"
if [ -z "${NO_BUILD:-}" ]; then
  "$root/scripts/install-deps.sh"
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" >/dev/null
  cmake --build "$build" -j "${JOBS:-$(nproc)}" --target citybench
fi
linz="$root/../shared/data/linz/linz_a_00_10.obj"
scenes=("$root/data/boxes.obj" "$root/data/eixample.obj" "$root/data/sample_city.bcn")
[ -f "$linz" ] && scenes+=("$linz") || echo "bench: $linz missing, Linz skipped" >&2
scenes+=(gen:city:400)
if [ -n "${QUICK:-}" ]; then
  args=(--walk-frames 4 --fly-frames 2 --sweep-frames 1 --pitches -60,-30,0,30,60 --cell-sizes 2,8 --budgets 0,8
        --wedge-widths 0.5,2 --resolutions 320x180,1280x720,1280x180)
else
  scenes+=(gen:city:10000)
  # The big city gets fewer frames: each scene's walk + fly-over must fit --scene-seconds.
  args=(--walk-frames 10 --fly-frames 4 --scene-seconds 45 --sweep-frames 2)
fi
# Cell size, resolution, budget and optimisation sweeps on a generated 400-block city; the pitch sweep
# (both projections) on every scene (thinned for the 10,000-block city to fit --scene-seconds).
start=$(date +%s)
"$build/tools/citybench/citybench" "${scenes[@]}" --out "$out" --size 1280x720 \
  --sweep-scenes city-400 "${args[@]}" "$@"
echo "bench: $(( $(date +%s) - start )) s; report in $out/report.md"
