#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs the whole suite (GL tests offscreen
# through EGL, no display needed). What CI runs (.ci/run).
#
#   scripts/test.sh [MODE] [CMAKE ARGS...]
#     all       (default) release, then sanitize, then fuzz
#     release   Release build in BUILD_DIR (default build/), the whole ctest suite
#     sanitize  AddressSanitizer + UndefinedBehaviorSanitizer build (CITY_SANITIZE) in SANITIZE_BUILD_DIR
#               (default build-sanitize/), the whole ctest suite: -O1 -g with assertions and the GL
#               debug-output callback on (NDEBUG unset), fast enough for the suite's throughput floors
#     fuzz      clang libFuzzer build (CITY_FUZZ, no player) in FUZZ_BUILD_DIR (default build-fuzz/),
#               a short fuzz run of each fuzz target (ctest -L fuzz); scripts/fuzz.sh fuzzes for longer
# Extra arguments go to CMake.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode=all
case "${1:-}" in all | release | sanitize | fuzz) mode=$1; shift ;; esac
"$root/scripts/install-deps.sh"

run_release() {
  local build="${BUILD_DIR:-$root/build}"
  echo "test.sh: release build in $build" >&2
  BUILD_DIR="$build" "$root/scripts/build.sh" "$@"
  ctest --test-dir "$build" --output-on-failure -j 2 --timeout 300
}

run_sanitize() {
  local build="${SANITIZE_BUILD_DIR:-$root/build-sanitize}"
  echo "test.sh: address+undefined sanitizer build in $build" >&2
  BUILD_DIR="$build" BUILD_TYPE=RelWithDebInfo "$root/scripts/build.sh" -DCITY_SANITIZE=ON \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g" "$@"
  # Mesa's llvmpipe driver leaks a few allocations it makes at load time and is unloaded before
  # LeakSanitizer reports, which leaves those stacks unsymbolized. Preloading the driver keeps it
  # mapped so that its frames have names, and scripts/lsan.supp suppresses leaks inside the driver only
  # (never in our code: the file lists driver libraries, nothing else).
  local preload="" asan dri
  asan="$(${CXX:-c++} -print-file-name=libasan.so)"
  for dri in /usr/lib/x86_64-linux-gnu/dri/swrast_dri.so /usr/lib/*/dri/swrast_dri.so; do
    if [ -f "$dri" ] && [ -f "$asan" ]; then preload="$asan $dri"; break; fi
  done
  LD_PRELOAD="$preload" \
    ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1" \
    LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    ctest --test-dir "$build" --output-on-failure -j 2 --timeout 900
}

run_fuzz() {
  local build="${FUZZ_BUILD_DIR:-$root/build-fuzz}"
  echo "test.sh: libFuzzer build in $build, short fuzz runs" >&2
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCITY_FUZZ=ON \
    -DCITY_BUILD_PLAYER=OFF "$@" >/dev/null
  cmake --build "$build" -j "$(nproc)" --target fuzz_barcelona fuzz_obj fuzz_cityjson fuzz_baked
  ctest --test-dir "$build" --output-on-failure -j 2 --timeout 600 -L fuzz
}

case "$mode" in
  release) run_release "$@" ;;
  sanitize) run_sanitize "$@" ;;
  fuzz) run_fuzz "$@" ;;
  all) run_release "$@" && run_sanitize "$@" && run_fuzz "$@" ;;
esac
