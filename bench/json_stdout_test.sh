#!/bin/sh
# json_stdout_test.sh <path to loadcomp_bench>: under --benchmark_format=json, stdout is one JSON
# document (the binary's own diagnostics go to stderr).
set -u
"$1" --benchmark_filter='^BM_FormatNumber_format_g9$' --benchmark_min_time=0.01 \
  --benchmark_format=json >"${TMPDIR:-/tmp}/loadcomp_bench_$$.json" || exit 1
python3 - "${TMPDIR:-/tmp}/loadcomp_bench_$$.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert [b["name"] for b in d["benchmarks"]] == ["BM_FormatNumber_format_g9"], d["benchmarks"]
PY
rc=$?
rm -f "${TMPDIR:-/tmp}/loadcomp_bench_$$.json"
exit $rc
