#!/bin/sh
# CTest: a 10 s `capstep run`, then its run.mcap read by @mcap/core from the npm registry
# (mcap_check.mjs). Skips (exit 77) where node or npm are missing or the registry is unreachable.
# Usage: mcap_npm_reader_test.sh CAPSTEP_EXE SOURCE_DIR WORK_DIR
set -eu
capstep=$1 src=$2 work=$3
"$src/npm_install.sh" "$work/npm" @mcap/core@2.2.2 fzstd@0.1.1
cp "$src/mcap_check.mjs" "$work/npm/mcap_check.mjs"
rm -rf "$work/run"
"$capstep" run --duration 10 --no-png --no-status --out "$work/run" > "$work/run.txt"
grep "MCAP log\|loop allocations" "$work/run.txt"
grep -q "loop allocations    0 after warm-up" "$work/run.txt" || {
  echo "FAIL: the loop allocated with the MCAP writer behind it"
  exit 1
}
"$capstep" log summary "$work/run/run.mcap" --json > "$work/summary.json"
node "$work/npm/mcap_check.mjs" "$work/run/run.mcap" "$work/summary.json"
