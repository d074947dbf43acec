#!/bin/sh
# `loadcomp replay` on logs as real robots write them: log_checks_test.sh <path to loadcomp>
# <scratch dir>. The measured rate against the configured one (refused, or adapted with
# --adapt-rate), ms timestamps and mm positions (--time-unit, --position-unit), a KUKA log
# (--log-format, the configuration's log section), implausible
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

# A KUKA log (X Y Z mm, A B C deg, t in ms): refused with loadcomp's names, naming the preset
# whose columns the header has; read with --log-format kuka or `log:` in the configuration, the
# same estimates and contact outputs as the log in loadcomp's columns.
python3 - "$dir/log.csv" "$dir/kuka.csv" <<'PY' || fail "writing the KUKA log"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
out = csv.writer(open(sys.argv[2], "w", newline=""))
keep = [k for k in rows[0] if k not in ("t", "px", "py", "pz", "qw", "qx", "qy", "qz")]
out.writerow(["t", "X", "Y", "Z", "A", "B", "C"] + keep)
for r in rows:
    w, x, y, z = (float(r[k]) for k in ("qw", "qx", "qy", "qz"))
    r00, r10 = 1 - 2 * (y * y + z * z), 2 * (x * y + w * z)
    r20, r21, r22 = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
    abc = (math.atan2(r10, r00), math.atan2(-r20, math.hypot(r00, r10)), math.atan2(r21, r22))
    out.writerow([repr(float(r["t"]) * 1e3)] + [repr(float(r[k]) * 1e3) for k in ("px", "py", "pz")]
                 + [repr(math.degrees(a)) for a in abc] + [r[k] for k in keep])
PY
run 2 --config "$dir/tare.yaml" --in "$dir/kuka.csv" --out "$dir/o.csv"
has err "kuka.csv:1: column 'px': required column missing from the header; the header has the kuka format's pose columns \(log.format: kuka, --log-format kuka\)"
run 0 --strict --log-format kuka --time-unit ms --config "$dir/tare.yaml" --in "$dir/kuka.csv" --out "$dir/o_kuka.csv"
has out "^  columns          t X Y Z A B C fx fy fz tx ty tz$"
printf 'contact:\n  offset: {mode: tare}\nlog: {format: kuka, time_unit: ms}\n' >"$dir/kuka.yaml"
run 0 --strict --config "$dir/kuka.yaml" --in "$dir/kuka.csv" --out "$dir/o_kuka_config.csv"
cmp -s "$dir/o_kuka.csv" "$dir/o_kuka_config.csv" || fail "--log-format and log: differ"
# The log's 9-digit quaternions are unit to ~1e-9, the angles' exactly: differentiated twice,
# that is up to ~1e-5 rad/s^2 of dw (1e-4 allowed), 1e-6 N of the wrenches.
python3 - "$dir/o_si.csv" "$dir/o_kuka.csv" <<'PY' || fail "the KUKA log's replay differs"
import csv, sys
want, got = (list(csv.reader(open(p))) for p in sys.argv[1:])
assert got[0] == want[0] and len(got) == len(want), (len(got), len(want))
worst = max(abs(float(a) - float(b)) for g, w in zip(got[1:], want[1:]) for a, b in zip(g, w))
assert worst < 1e-4, worst
PY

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
