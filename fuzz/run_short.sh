#!/bin/sh
# ctest's short fuzz run: run_short.sh FUZZER CORPUS WORKDIR RUNS. Copies the corpus (the run adds
# inputs to it; the sources stay untouched), then runs the seeds plus RUNS mutations; a crash fails.
set -eu
fuzzer=$1 corpus=$2 work=$3 runs=$4
rm -rf "$work" && mkdir -p "$work/corpus" "$work/artifacts"
cp "$corpus"/* "$work/corpus/"
exec "$fuzzer" -runs="$runs" -max_len=65536 -rss_limit_mb=2048 -malloc_limit_mb=512 -timeout=30 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" "$work/corpus"
