#!/bin/sh
# `loadcomp demo --quick --json`: demo_json_test.sh <path to loadcomp> <report dir>. Exit 0, stdout
# one JSON object (passed, every figure of merit with its bound), the progress on stderr; the
# report folder is what demo/report_test.cpp then checks.
set -u
loadcomp=$1
dir=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
mkdir -p "$(dirname "$dir")" || exit 1
"$loadcomp" demo --quick --json --out-dir "$dir" >"$dir.json" 2>"$dir.err" ||
  fail "demo exited $?: $(cat "$dir.err") $(cat "$dir.json")"
[ -s "$dir.err" ] || fail "no progress on stderr"
python3 - "$dir.json" <<'PY' || fail "demo --json: $(cat "$dir.json")"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["command"] == "demo" and d["passed"] is True and d["failures"] == [], d
assert len(d["merits"]) > 10, d
for m in d["merits"]:
    assert set(m) >= {"id", "what", "value", "unit", "bound", "ok"}, m
    assert m["ok"] is True, m
    assert (m["bound"] is None) == ("limit" not in m), m
assert d["report_md"].endswith("report.md"), d
PY
echo "demo --json: OK"
