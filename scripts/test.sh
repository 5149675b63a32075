#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs the whole suite (GL tests offscreen
# through EGL, no display needed). Set BUILD_DIR to build elsewhere; extra arguments go to CMake.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
"$root/scripts/install-deps.sh"
BUILD_DIR="$build" "$root/scripts/build.sh" "$@"
ctest --test-dir "$build" --output-on-failure -j 2 --timeout 300
