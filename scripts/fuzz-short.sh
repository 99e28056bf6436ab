#!/bin/bash
# Builds the libFuzzer targets (clang, ASan+UBSan, separate build dir) and runs each for a short
# time from the seed corpus in tests/fuzz/corpus/<target>. Any crash or sanitizer report fails.
#
#   scripts/fuzz-short.sh [SECONDS_PER_TARGET]      (default 30)
#
# A longer run (hours, all cores) is described in docs/drivers.md.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-30}
build=build-fuzz
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCAPSTEP_BUILD_FUZZERS=ON -DCAPSTEP_SANITIZE=address -DCAPSTEP_BUILD_TESTS=OFF \
  -DCAPSTEP_BUILD_BENCHMARKS=OFF >/dev/null
targets="dxl_parser_fuzz can_decoder_fuzz"
# shellcheck disable=SC2086
cmake --build "$build" -j2 --target $targets
for t in $targets; do
  seeds="tests/fuzz/corpus/${t%_fuzz}"
  work=$(mktemp -d)
  cp "$seeds"/* "$work"/ 2>/dev/null || true
  echo "fuzz: $t for ${secs}s"
  "$build/tests/fuzz/$t" -max_total_time="$secs" -print_final_stats=1 -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$build/$t-" "$work" 2>&1 | tail -n 12
  rm -rf "$work"
done
echo "fuzz: no crashes"
