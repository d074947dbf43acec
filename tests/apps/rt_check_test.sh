#!/bin/sh
# `loadcomp rt-check`: rt_check_test.sh <path to loadcomp> <scratch dir>. Checks the exit code
# and the report's format (not its timing values, which depend on the machine), and that bad
# options and configurations fail.
set -u
loadcomp=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }

"$loadcomp" rt-check --rate 500 --seconds 1 >"$dir/out.txt" 2>"$dir/err.txt" ||
  fail "rt-check exited $?: $(cat "$dir/err.txt")"
out=$dir/out.txt
expect() { grep -Eq "$1" "$out" || fail "no line matching '$1' in: $(cat "$out")"; }
expect '^rt-check: 500 Hz, 500 cycles \(1 s\), simulated hand guiding$'
expect '^scheduling: (SCHED_FIFO priority [0-9]+|normal \(SCHED_FIFO refused: .+\))$'
expect '^memory: (locked \(mlockall\)|not locked \(mlockall: .+\))$'
expect '^us +p50 +p90 +p99 +p99\.9 +max$'
expect '^cycle time( +[0-9]+\.[0-9]{2}){5}$'
expect '^wake-up jitter( +-?[0-9]+\.[0-9]{2}){5}$'
expect '^overruns: [0-9]+ of 500 cycles'
expect '^faults: [0-9]+ of 500 cycles; pipeline started, offset known$'
[ "$(wc -l <"$out")" -eq 8 ] || fail "expected 8 lines: $(cat "$out")"

# --json: the same report as one JSON object.
"$loadcomp" rt-check --rate 500 --seconds 1 --json >"$dir/out.json" 2>"$dir/err.txt" ||
  fail "rt-check --json exited $?: $(cat "$dir/err.txt")"
python3 - "$dir/out.json" <<'PY' || fail "rt-check --json: $(cat "$dir/out.json")"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["command"] == "rt-check" and d["rate"] == 500 and d["cycles"] == 500, d
assert d["ready"] is True and 0 <= d["overruns"] <= 500, d
for key in ("cycle_time_us", "wakeup_jitter_us"):
    p = d[key]
    assert p["p50"] <= p["p90"] <= p["p99"] <= p["p99.9"] <= p["max"], d
PY

# Too short to start: exit 1 with a hint naming --seconds and the offset window.
"$loadcomp" rt-check --seconds 0.3 >/dev/null 2>"$dir/short.err"
rc=$?
[ $rc -eq 1 ] || fail "--seconds 0.3 exited $rc, expected 1"
grep -q "did not start within --seconds 0.3: .*contact.offset.window = 0.5 s); give a longer --seconds" \
  "$dir/short.err" || fail "no hint: $(cat "$dir/short.err")"

# Bad options and configurations.
"$loadcomp" rt-check --rate 0 --seconds 1 >/dev/null 2>&1 && fail "--rate 0 accepted"
"$loadcomp" rt-check --seconds -1 >/dev/null 2>&1 && fail "--seconds -1 accepted"
printf 'admittance:\n  max_linear_speed: -1\n' >"$dir/bad.yaml"
"$loadcomp" rt-check --seconds 0.1 --config "$dir/bad.yaml" >/dev/null 2>"$dir/bad.err"
rc=$?
[ $rc -eq 5 ] || fail "bad configuration exited $rc, expected 5"
grep -q "bad.yaml:2: admittance.max_linear_speed" "$dir/bad.err" ||
  fail "stderr lacks the line: $(cat "$dir/bad.err")"
echo "rt-check: OK"
