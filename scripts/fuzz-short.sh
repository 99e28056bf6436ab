#!/bin/bash
# Builds the libFuzzer targets (clang, ASan+UBSan, separate build dir, the libraries coverage-
# instrumented) and runs each for a short time from the seed corpus in tests/fuzz/corpus/<target>
# (the loaders: the shipped URDF and YAML files). Any crash or sanitizer report fails; the final
# stats line shows the edges covered (cov:).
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
targets="dxl_parser_fuzz can_decoder_fuzz urdf_model_fuzz config_yaml_fuzz"
# shellcheck disable=SC2086
cmake --build "$build" -j2 --target $targets
for t in $targets; do
  seeds="tests/fuzz/corpus/${t%_fuzz}"
  work=$(mktemp -d)
  cp "$seeds"/* "$work"/ 2>/dev/null || true
  # The shipped files seed the loaders (the YAML target's first byte picks the loader).
  case $t in
    urdf_model_fuzz) cp models/*.urdf "$work"/ ;;
    config_yaml_fuzz)
      i=0
      for f in config/balance.yaml config/robot.yaml config/sim.yaml config/actuation.yaml \
        config/hardware.yaml; do
        { printf "\\x$(printf %02x $i)"; cat "$f"; } >"$work/seed-$i.yaml"
        i=$((i + 1))
      done ;;
  esac
  echo "fuzz: $t for ${secs}s"
  log="$build/$t.log"
  if ! "$build/tests/fuzz/$t" -max_total_time="$secs" -print_final_stats=1 -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$build/$t-" "$work" >"$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz: $t failed (artifact in $build/$t-*)"
    exit 1
  fi
  # The last status line (cov: edges, ft: features) and the final stats.
  grep -E "^#[0-9]+[[:space:]]+DONE" "$log" | tail -n 1
  grep -E "^stat::(number_of_executed_units|new_units_added|peak_rss_mb)" "$log"
  rm -rf "$work"
done
echo "fuzz: no crashes"
