#!/bin/sh
# The command line's contract: cli_contract_test.sh <path to loadcomp> <scratch dir>.
# Every failure exits with a code of the table in apps/loadcomp/README.md (never CLI11's own
# 100-plus codes), unknown subcommands and options are named as such, --version and `help`
# answer on stdout, results go to stdout and diagnostics to stderr, `--json` prints one JSON
# object, and the messages name what the user controls.
set -u
loadcomp=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }

# expect CODE PATTERN ARGS...: runs loadcomp ARGS, expects exit CODE and stderr matching PATTERN
# (grep -E); stdout must be empty for a failure.
expect() {
  code=$1 pattern=$2
  shift 2
  "$loadcomp" "$@" >"$dir/out" 2>"$dir/err"
  rc=$?
  [ $rc -eq "$code" ] || fail "loadcomp $*: exit $rc, expected $code: $(cat "$dir/err")"
  grep -Eq -- "$pattern" "$dir/err" || fail "loadcomp $*: stderr lacks '$pattern': $(cat "$dir/err")"
  [ "$code" -eq 0 ] || [ ! -s "$dir/out" ] || fail "loadcomp $*: a failure wrote to stdout: $(cat "$dir/out")"
  # A readable message: one line, no 300-digit numbers.
  [ "$(wc -l <"$dir/err")" -eq 1 ] || fail "loadcomp $*: more than one line: $(cat "$dir/err")"
  grep -Eq '[0-9]{16}' "$dir/err" && fail "loadcomp $*: unreadable number: $(cat "$dir/err")"
  return 0
}

"$loadcomp" generate --seconds 2 --out "$dir/log.csv" >"$dir/generate.out" 2>"$dir/generate.err" ||
  fail "generate exited $?"
grep -q "^generate: 1000 rows of minjerk at 500 Hz" "$dir/generate.out" ||
  fail "generate's result not on stdout: $(cat "$dir/generate.out")"
[ -s "$dir/generate.err" ] && fail "generate's diagnostics: $(cat "$dir/generate.err")"

# 4: the command line.
expect 4 "^loadcomp: no subcommand given; the subcommands are help, replay, "
expect 4 "^loadcomp: unknown subcommand 'frobnicate'; the subcommands are help, replay, " frobnicate
expect 4 "^loadcomp: unknown option '--bogus'" --bogus
expect 4 "^loadcomp replay: unknown option '--bogus' \(loadcomp help replay\)$" replay --bogus
expect 4 "^loadcomp replay: --out is required" replay --in "$dir/log.csv"
expect 4 "^loadcomp replay: unexpected argument 'extra'" replay --in "$dir/log.csv" --out "$dir/o.csv" extra
expect 4 "^loadcomp rt-check: --rate: must be > 0, got 0 " rt-check --rate 0
expect 4 "^loadcomp rt-check: --seconds: must be > 0, got -1 " rt-check --seconds -1
expect 4 "^loadcomp rt-check: --priority: must be in \[1, 99\], got 100 " rt-check --priority 100
expect 4 "^loadcomp generate: --rate: expected a number, got 'fast'" generate --rate fast --out "$dir/x.csv"
expect 4 "^loadcomp help: unknown subcommand 'nope'" help nope
expect 4 "^loadcomp excite: --seconds must exceed 4 s \(the trajectory fades in and out over 2 s each\), got 2$" \
  excite --seconds 2 --out "$dir/x.csv"
expect 4 "^loadcomp excite: --center-rotation must be a unit quaternion \(w x y z\) within \|norm - 1\| <= 0.001, its norm is 0.98994" \
  excite --center-rotation 0.7 0 0 0.7 --out "$dir/x.csv"
[ -e "$dir/x.csv" ] && fail "a refused command left $dir/x.csv"

# 6: files. A missing --config and a missing --in give the same code, with the OS's reason.
expect 6 "^loadcomp: cannot read --in $dir/absent.csv: No such file or directory$" \
  replay --in "$dir/absent.csv" --out "$dir/o.csv"
expect 6 "^loadcomp: cannot read --config $dir/absent.yaml: No such file or directory$" \
  replay --config "$dir/absent.yaml" --in "$dir/log.csv" --out "$dir/o.csv"
expect 6 "^loadcomp: cannot read --config $dir: is a directory$" \
  rt-check --config "$dir" --seconds 0.1
expect 6 "^loadcomp: cannot write --out $dir/none/o.csv: No such file or directory$" \
  replay --in "$dir/log.csv" --out "$dir/none/o.csv"
# identify checks --out before the fit: nothing is printed, the refusal is immediate.
expect 6 "^loadcomp: cannot write --out $dir/none/load.yaml: No such file or directory$" \
  identify --in "$dir/log.csv" --out "$dir/none/load.yaml"
# The writability check leaves nothing behind.
"$loadcomp" replay --in "$dir/absent.csv" --out "$dir/fresh.csv" 2>/dev/null
[ -e "$dir/fresh.csv" ] && fail "a refused replay created its output"

# 5: configuration. A quoted number is a YAML string.
printf 'load:\n  mass: "1.5"\n' >"$dir/string_mass.yaml"
expect 5 "string_mass.yaml:2: load.mass: expected a number, got the string \"1.5\"" \
  replay --config "$dir/string_mass.yaml" --in "$dir/log.csv" --out "$dir/o.csv"
printf 'flange_to_sensor:\n  rotation: [0.7, 0, 0, 0.7]\n' >"$dir/rotation.yaml"
expect 5 "rotation.yaml:2: flange_to_sensor.rotation: must be a unit quaternion \(w, x, y, z\) within \|norm - 1\| <= 0.001, its norm is 0.98994" \
  replay --config "$dir/rotation.yaml" --in "$dir/log.csv" --out "$dir/o.csv"
# A rotation from a drawing, [0.7071, 0, 0, 0.7071], is within the tolerance.
printf 'flange_to_sensor:\n  rotation: [0.7071, 0, 0, 0.7071]\ncontact:\n  offset: {mode: tare}\n' \
  >"$dir/drawing.yaml"
"$loadcomp" replay --config "$dir/drawing.yaml" --in "$dir/log.csv" --out "$dir/o.csv" >/dev/null ||
  fail "a rotation from a drawing refused"

# 2: malformed input. A semicolon-separated log names the delimiter.
tr ',' ';' <"$dir/log.csv" >"$dir/semicolon.csv"
expect 2 "semicolon.csv:1: column 't': required column missing from the header \(the header is one field, 't;px;.*fields must be separated by ',', not ';'\)$" \
  replay --in "$dir/semicolon.csv" --out "$dir/o.csv"

# No CLI11 exit code leaks (CLI11 uses 100-plus) for any mistake on the command line.
for args in "replay" "generate" "rt-check --rate" "identify --in" "replay --in" \
            "excite --workspace 1 2" "generate --trajectory circle --out $dir/x.csv"; do
  # shellcheck disable=SC2086
  "$loadcomp" $args >/dev/null 2>&1
  rc=$?
  [ $rc -eq 4 ] || fail "loadcomp $args exited $rc, expected 4"
done

# 0: --version, help, --help on stdout.
"$loadcomp" --version >"$dir/out" 2>"$dir/err" || fail "--version exited $?"
grep -Eq '^loadcomp [0-9]+\.[0-9]+\.[0-9]+$' "$dir/out" || fail "--version: $(cat "$dir/out")"
"$loadcomp" help >"$dir/out" 2>"$dir/err" || fail "help exited $?"
grep -q "^Usage: loadcomp \[OPTIONS\] SUBCOMMAND" "$dir/out" || fail "help: $(cat "$dir/out")"
grep -q "^  identify " "$dir/out" || fail "help lacks the subcommands: $(cat "$dir/out")"
"$loadcomp" help replay >"$dir/out" 2>"$dir/err" || fail "help replay exited $?"
grep -q -- "--in" "$dir/out" || fail "help replay: $(cat "$dir/out")"
"$loadcomp" replay --help >"$dir/out2" 2>"$dir/err" || fail "replay --help exited $?"
cmp -s "$dir/out" "$dir/out2" || fail "help replay differs from replay --help"

# --json: one JSON object on stdout, nothing on stderr.
"$loadcomp" replay --json --in "$dir/log.csv" --out "$dir/o.csv" >"$dir/replay.json" 2>"$dir/err" ||
  fail "replay --json exited $?"
[ -s "$dir/err" ] && fail "replay --json diagnostics: $(cat "$dir/err")"
python3 - "$dir/replay.json" <<'PY' || fail "replay --json: $(cat "$dir/replay.json")"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["command"] == "replay" and d["rows_read"] == 1000 and d["rows_written"] == 1000, d
assert d["rejected"] == [] and d["contact"] is True and d["offset_known"] is True, d
assert len(d["offset"]) == 6 and abs(d["offset"][0] - 1.5) < 0.1, d
PY

# generate --config honours the configuration's rate unless --rate is given.
printf 'rate: 250\n' >"$dir/rate.yaml"
"$loadcomp" generate --config "$dir/rate.yaml" --seconds 1 --rest 0 --out "$dir/g250.csv" >"$dir/out" ||
  fail "generate --config exited $?"
grep -q " at 250 Hz" "$dir/out" || fail "generate ignored the configuration's rate: $(cat "$dir/out")"
awk -F, 'NR == 3 { if ($1 - t != 0.004) exit 1 } { t = $1 }' "$dir/g250.csv" ||
  fail "generate --config: rows not 4 ms apart"
"$loadcomp" generate --config "$dir/rate.yaml" --rate 100 --seconds 1 --rest 0 --out "$dir/g100.csv" \
  >"$dir/out" || fail "generate --config --rate exited $?"
grep -q " at 100 Hz" "$dir/out" || fail "--rate did not win over the configuration: $(cat "$dir/out")"
echo "cli_contract_test: OK"
