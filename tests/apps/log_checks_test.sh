#!/bin/sh
# `loadcomp replay` on logs as real robots write them: log_checks_test.sh <path to loadcomp>
# <scratch dir>. The measured rate against the configured one (refused, or adapted with
# --adapt-rate), ms timestamps and mm positions (--time-unit, --position-unit), implausible
# motion (a warning, a failure under --strict), a header-only log, too many rejected rows.
set -u
loadcomp=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }
# run CODE ARGS...: loadcomp replay ARGS, expecting exit CODE; stdout in out, stderr in err.
run() {
  code=$1
  shift
  "$loadcomp" replay "$@" >"$dir/out" 2>"$dir/err"
  rc=$?
  [ $rc -eq "$code" ] || fail "replay $*: exit $rc, expected $code: $(cat "$dir/err")"
}
has() { grep -Eq -- "$2" "$dir/$1" || fail "$1 lacks '$2': $(cat "$dir/$1")"; }

"$loadcomp" generate --seconds 4 --out "$dir/log.csv" >/dev/null || fail "generate exited $?"
"$loadcomp" generate --seconds 2 --rate 250 --out "$dir/250.csv" >/dev/null || fail "generate exited $?"
printf 'contact:\n  offset: {mode: tare}\n' >"$dir/tare.yaml"

# The rate: 250 Hz replayed at the configured 500 Hz is refused, naming both and the way out.
run 1 --in "$dir/250.csv" --out "$dir/o.csv"
has err "^loadcomp replay: .*250.csv: the log's rate is 250 Hz \(median time step 4 ms .*\), the configured rate 500 Hz: they differ by more than 10 %.*--adapt-rate"
[ -e "$dir/o.csv" ] && fail "a refused replay left its output"
run 0 --adapt-rate --in "$dir/250.csv" --out "$dir/o.csv"
has out "^  rate             250 Hz measured \(median time step\), 500 Hz configured: the filters ran at the measured rate$"
printf 'rate: 250\n' >"$dir/250.yaml"
run 0 --config "$dir/250.yaml" --in "$dir/250.csv" --out "$dir/o.csv"
has out "^  rate             250 Hz measured \(median time step\), 250 Hz configured$"

# Milliseconds: refused with the unit that fits, read with --time-unit ms.
awk -F, -v OFS=, 'NR > 1 { $1 = $1 * 1000 } 1' "$dir/log.csv" >"$dir/ms.csv"
run 1 --in "$dir/ms.csv" --out "$dir/o.csv"
has err "read as ms, the t column gives 500 Hz"
run 0 --time-unit ms --in "$dir/ms.csv" --out "$dir/o.csv"
has out "rows written     2000"
[ -s "$dir/err" ] && fail "--time-unit ms: $(cat "$dir/err")"

# Millimetres read as metres: |v| beyond any robot, a warning, a failure under --strict.
awk -F, -v OFS=, 'NR > 1 { $2 = $2 * 1000; $3 = $3 * 1000; $4 = $4 * 1000 } 1' "$dir/log.csv" >"$dir/mm.csv"
run 0 --config "$dir/tare.yaml" --in "$dir/mm.csv" --out "$dir/o.csv"
has err "^loadcomp replay: warning: .*mm.csv:[0-9]+: [0-9]+ rows with \|v\| > max_speed = 10 \(worst [0-9.]+; units m, s, rad\): beyond any robot; wrong units"
has out "IMPLAUSIBLE"
run 1 --strict --config "$dir/tare.yaml" --in "$dir/mm.csv" --out "$dir/o.csv"
has err "^loadcomp replay: .*mm.csv:[0-9]+: [0-9]+ rows with \|v\| > max_speed"
run 0 --strict --position-unit mm --config "$dir/tare.yaml" --in "$dir/mm.csv" --out "$dir/o.csv"
[ -s "$dir/err" ] && fail "--position-unit mm: $(cat "$dir/err")"
run 0 --strict --config "$dir/tare.yaml" --in "$dir/log.csv" --out "$dir/o_si.csv"
[ "$(wc -l <"$dir/o.csv")" -eq "$(wc -l <"$dir/o_si.csv")" ] || fail "the mm replay lost rows"

# A header-only log is malformed input.
head -n 1 "$dir/log.csv" >"$dir/header.csv"
run 2 --in "$dir/header.csv" --out "$dir/o.csv"
has err "header.csv:1: a header but no data rows"

# Two logs one after the other: half the rows rejected, more than the 1 % allowed.
{ cat "$dir/log.csv"; tail -n +2 "$dir/log.csv"; } >"$dir/twice.csv"
run 1 --in "$dir/twice.csv" --out "$dir/o.csv"
has err "twice.csv: 50 % of the 4000 rows have a rejected pose, more than --max-rejected-share 0.01"
has out "rows rejected    2000"
run 0 --max-rejected-share 0.5 --json --in "$dir/twice.csv" --out "$dir/o.csv"
python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); assert d["pose_rejected_share"] == 0.5 and abs(d["measured_rate"] - 500) < 1e-6, d' \
  "$dir/out" || fail "--json: $(cat "$dir/out")"
echo "log_checks_test: OK"
