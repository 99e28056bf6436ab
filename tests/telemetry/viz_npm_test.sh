#!/bin/sh
# CTest: `capstep run --viz` read by @foxglove/ws-protocol from the npm registry (viz_check.mjs):
# channels, rates, /tf, parameters; a second client stalls for 10 s. Then the run must show 0 loop
# allocations, the stalled client's drops counted, no log record dropped, overruns under 1 % of
# the cycles, and the parameter change in run.mcap's /events. Skips (77) without node/npm or the npm registry.
# Usage: viz_npm_test.sh CAPSTEP_EXE SOURCE_DIR NPM_DIR
set -eu
capstep=$1 src=$2 npm_dir=$3
"$src/npm_install.sh" "$npm_dir" @foxglove/ws-protocol@0.8.0 ws@8.18.0
cp "$src/viz_check.mjs" "$npm_dir/viz_check.mjs"
pid=
work=$(mktemp -d "${TMPDIR:-/tmp}/capstep-viz-test.XXXXXX")
trap '[ -n "$pid" ] && kill "$pid" 2>/dev/null || true; rm -rf "$work"' EXIT
# Port 0: the kernel picks a free one; the run says which.
"$capstep" run --viz 0 --duration 12 --no-png --no-status --out "$work/run" > "$work/run.txt" 2>&1 &
pid=$!
url=
for _ in $(seq 1 100); do
  url=$(sed -n 's/^live stream on \(ws:[^ ]*\).*/\1/p' "$work/run.txt")
  [ -n "$url" ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
[ -n "$url" ] || { cat "$work/run.txt"; echo "FAIL: the run did not start its live stream"; exit 1; }
node "$npm_dir/viz_check.mjs" "$url" 10
wait "$pid"
grep "live stream\|overrun cycles\|loop allocations" "$work/run.txt"
fail() { echo "FAIL: $1"; exit 1; }
grep -q "loop allocations    0 after warm-up" "$work/run.txt" ||
  fail "the loop allocated with clients connected and a parameter changed"
# The loop never touches the stream; what a stalled client could cost it is CPU. Overruns on a
# shared 2-core machine come from the host (late wake-ups: 4 to 28 per 12 s run with or without
# the stream, docs/observability.md), so the bound is 1 % of the cycles, far below what a blocked
# logger or loop would show (every cycle of the stall).
node -e '
  const s = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
  const max = Math.floor(s.cycles / 100);
  console.log(`overruns ${s.overrun_cycles} (at most ${max}), stream drops ${s.viz.dropped}, ` +
              `clients ${s.viz.clients}, log records dropped ${s.log_dropped}`);
  if (s.viz.clients < 2) throw new Error("both clients counted");
  if (!(s.viz.dropped > 0)) throw new Error("the stalled client dropped nothing: an unbounded queue?");
  if (s.log_dropped !== 0) throw new Error("the logger fell behind with a stalled client");
  if (s.overrun_cycles > max) throw new Error("the loop overran with a stalled client");
' "$work/run/summary.json"
"$capstep" log csv "$work/run/run.mcap" --out "$work/csv" > /dev/null
grep -rq "controller.open_loop_step_time = 0.5 (was " "$work/csv" ||
  fail "the parameter change set over the stream is not in run.mcap's /events"
echo "ok: the parameter change is in run.mcap's /events"
