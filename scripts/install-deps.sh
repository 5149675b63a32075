#!/usr/bin/env bash
# Installs the Debian packages the project builds and tests with. Does nothing when all are present.
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config
  libopenmesh-dev libglm-dev libopenexr-dev zlib1g-dev libpng-dev nlohmann-json3-dev libcxxopts-dev
  libglfw3-dev libepoxy-dev libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  libsimdjson-dev libcitygml-dev # CityJSON and CityGML readers
  libglu1-mesa-dev # the GLU tessellator: roof polygons into triangles
  libgtest-dev
  gnuplot-nox
  clang libclang-rt-14-dev # the libFuzzer build (scripts/test.sh fuzz, scripts/fuzz.sh); gcc's sanitizers come with g++
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}" >&2
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
