#!/usr/bin/env bash
# The main job on the bundled sample city: installs what is missing, builds, bakes data/sample_city.bcn
# into out/sample_city/, and renders a street-level screenshot (textured and class view) offscreen.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
out="${OUT_DIR:-$root/out}"
"$root/scripts/install-deps.sh"
BUILD_DIR="$build" "$root/scripts/build.sh"
mkdir -p "$out"
"$build/tools/citybake/citybake" "$root/data/sample_city.bcn" -o "$out/sample_city" --report "$out/sample_city_report.json"
camera=(--camera 123.3,1.7,-10 --yaw 80 --pitch 0 --size 1280x720)
"$build/runtime/cityplay" "$out/sample_city" --offscreen "${camera[@]}" --screenshot "$out/sample_city.png" \
  --stats "$out/sample_city_stats.json"
"$build/runtime/cityplay" "$out/sample_city" --offscreen "${camera[@]}" --shading classes \
  --screenshot "$out/sample_city_classes.png"
echo "run-sample: baked city in $out/sample_city, screenshots $out/sample_city.png and $out/sample_city_classes.png"
echo "run-sample: walk it with: $build/runtime/cityplay $out/sample_city"
