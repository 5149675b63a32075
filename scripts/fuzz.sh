#!/usr/bin/env bash
# Fuzzes one target: scripts/fuzz.sh TARGET SECONDS [libFuzzer options...]
# TARGET: fuzz_barcelona (Barcelona-style reader + bake), fuzz_obj (OBJ pre-pass + OpenMesh + bake),
# fuzz_cityjson (CityJSON / CityJSONSeq reader + bake), fuzz_baked (the baked-folder reader cityplay uses). Builds with clang into BUILD_DIR (default
# build-fuzz/, -DCITY_FUZZ=ON: libFuzzer + ASan + UBSan), then fuzzes for SECONDS at low priority (NICE,
# default 19). The working corpus is BUILD_DIR/corpus/TARGET (seeded from
# fuzz/corpus/TARGET, kept between runs); crash inputs land in BUILD_DIR/crashes/TARGET/. Copy a crash
# input into fuzz/corpus/TARGET/ when fixing it: the <target>_replay tests replay that folder in every build.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ $# -lt 2 ]; then
  echo "usage: scripts/fuzz.sh fuzz_barcelona|fuzz_obj|fuzz_cityjson|fuzz_baked SECONDS [libFuzzer options...]" >&2
  exit 64
fi
target=$1 seconds=$2
shift 2
case "$target" in fuzz_barcelona | fuzz_obj | fuzz_cityjson | fuzz_baked) ;; *)
  echo "fuzz.sh: unknown target '$target'" >&2
  exit 64
  ;;
esac
build="${BUILD_DIR:-$root/build-fuzz}"
if [ ! -f "$build/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCITY_FUZZ=ON \
    -DCITY_BUILD_PLAYER=OFF >/dev/null
fi
cmake --build "$build" --target "$target" -j "${BUILD_JOBS:-$(nproc)}"
corpus="$build/corpus/$target" crashes="$build/crashes/$target"
mkdir -p "$corpus" "$crashes"
cp -n "$root/fuzz/corpus/$target"/* "$corpus/" 2>/dev/null || true
if [ "$target" = fuzz_baked ]; then # fresh seeds from this checkout's format (the committed ones may be older)
  CITY_FUZZ_WRITE_SEEDS="$corpus" "$build/fuzz/$target"
fi
# ASan's leak check at exit stays on; -timeout flags hangs (a slow input is a finding too).
exec nice -n "${NICE:-19}" "$build/fuzz/$target" -max_total_time="$seconds" \
  -max_len=65536 -rss_limit_mb=2048 -malloc_limit_mb=512 -timeout=30 -print_final_stats=1 -artifact_prefix="$crashes/" "$@" "$corpus"
