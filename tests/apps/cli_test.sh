#!/bin/sh
# End-to-end test of the loadcomp executable: cli_test.sh <path to loadcomp> <scratch dir>.
# generate -> replay succeeds; a malformed log exits 2 naming its line; a missing column
# exits 2 naming it; bad options fail.
set -u
loadcomp=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }

"$loadcomp" generate --trajectory sinusoid --seconds 2 --rate 500 --flip-sign-every 300 \
  --seed 3 --out "$dir/log.csv" || fail "generate exited $?"
"$loadcomp" replay --in "$dir/log.csv" --out "$dir/out.csv" 2>"$dir/replay.err" ||
  fail "replay exited $?: $(cat "$dir/replay.err")"
[ "$(wc -l <"$dir/out.csv")" -eq 1001 ] || fail "expected 1001 output lines"
grep -q "rows written     1000" "$dir/replay.err" || fail "summary: $(cat "$dir/replay.err")"
grep -qi nan "$dir/out.csv" && fail "NaN in the output"

# A malformed row on file line 5.
{ head -n 4 "$dir/log.csv"; echo "0.008,0.5,abc,0.4,1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0";
  tail -n +6 "$dir/log.csv"; } >"$dir/bad.csv"
"$loadcomp" replay --in "$dir/bad.csv" --out "$dir/bad_out.csv" 2>"$dir/bad.err"
rc=$?
[ $rc -eq 2 ] || fail "malformed log exited $rc, expected 2"
grep -q "bad.csv:5: column 'py'" "$dir/bad.err" || fail "stderr lacks the line: $(cat "$dir/bad.err")"
[ -e "$dir/bad_out.csv" ] && fail "partial output left behind"

# A missing column.
cut -d, -f1-7 "$dir/log.csv" >"$dir/no_qz.csv"
"$loadcomp" replay --in "$dir/no_qz.csv" --out "$dir/no_qz_out.csv" 2>"$dir/no_qz.err"
rc=$?
[ $rc -eq 2 ] || fail "missing column exited $rc, expected 2"
grep -q "'qz'" "$dir/no_qz.err" || fail "stderr lacks the column: $(cat "$dir/no_qz.err")"

# A configuration file: the repository's default one works, an invalid one fails with 1.
config="$(dirname "$0")/../../config/default.yaml"
"$loadcomp" replay --config "$config" --in "$dir/log.csv" --out "$dir/out_cfg.csv" 2>/dev/null ||
  fail "replay with $config exited $?"
printf 'differentiator:\n  bogus: 1\n' >"$dir/bad.yaml"
"$loadcomp" replay --config "$dir/bad.yaml" --in "$dir/log.csv" --out "$dir/x.csv" 2>/dev/null
rc=$?
[ $rc -eq 1 ] || fail "invalid configuration exited $rc, expected 1"

# Unreadable input and invalid options fail.
"$loadcomp" replay --in "$dir/absent.csv" --out "$dir/x.csv" 2>/dev/null && fail "absent input accepted"
"$loadcomp" generate --rate 0 --out "$dir/x.csv" 2>/dev/null && fail "rate 0 accepted"
"$loadcomp" generate --trajectory circle --out "$dir/x.csv" 2>/dev/null && fail "bad trajectory accepted"
echo "cli_test: OK"
