#!/usr/bin/env bash
# The standard citybench run: the sample scenes, the Linz tile and generated cities (one of Barcelona's
# size, ~10,000 blocks) at 1280x720, column renderer against original-mesh rasterization, with sweeps.
# Writes bench-report/ (report.md, CSV, PNG plots); about 10-15 minutes on llvmpipe with 2 cores.
#   scripts/bench.sh                 # everything
#   QUICK=1 scripts/bench.sh         # a few frames per scene, no 10,000-block city (about 6 minutes)
#   scripts/bench.sh --size 640x360  # extra arguments go to citybench (see citybench --help)
#   CITY=1 scripts/bench.sh          # city scale instead: whole Linz (2.54M triangles), the 85,000-building
#                                    # stand-in and the 10,000-block city; few frames, no sweeps (whole
#                                    # Linz alone: ~8 min for 4 frames at 1280x720 on llvmpipe, 2 cores)
#   CITY=path/linz_all.obj scripts/bench.sh   # the same with that whole-city file
# Whole Linz: CITY's path, else ../shared/data/linz/linz_all.obj, else its .xz unpacked into $TMPDIR.
# Environment: BUILD_DIR (default build/), OUT_DIR (default bench-report/), NO_BUILD=1 to skip the build.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
out="${OUT_DIR:-$root/bench-report}"
if [ -z "${NO_BUILD:-}" ]; then
  "$root/scripts/install-deps.sh"
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" >/dev/null
  cmake --build "$build" -j "${JOBS:-$(nproc)}" --target citybench citygen
fi
if [ -n "${CITY:-}" ]; then
  # City scale: each frame of a whole city costs seconds on llvmpipe, so few frames and no sweeps.
  tmp="${TMPDIR:-/tmp}"
  linz="$root/../shared/data/linz/linz_all.obj"
  [ "$CITY" != 1 ] && linz="$CITY"
  if [ ! -f "$linz" ] && [ -f "$linz.xz" ]; then
    xz -dc "$linz.xz" > "$tmp/linz_all.obj"
    linz="$tmp/linz_all.obj"
  fi
  scenes=()
  [ -f "$linz" ] && scenes+=("$linz") || echo "bench: $linz missing, whole Linz skipped" >&2
  standin="$tmp/city_standin.obj" # data/README.md: the whole-city stand-in of issue 5
  [ -f "$standin" ] || "$build/tools/scenegen/citygen" city --blocks 2300 --gables 0.7 --kinks 0.7 --floors \
    --terrain-slope 0.02 --triangulate --no-uv --offset 447000,5350000 --obj "$standin" >/dev/null
  scenes+=("$standin" gen:city:10000)
  start=$(date +%s)
  "$build/tools/citybench/citybench" "${scenes[@]}" --out "$out" --size 1280x720 --walk-frames 4 --fly-frames 2 \
    --high-frames 2 --sweeps none "$@"
  echo "bench: $(( $(date +%s) - start )) s; report in $out/report.md"
  exit 0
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
