#!/bin/sh
# End-to-end test of the loadcomp executable: cli_test.sh <path to loadcomp> <scratch dir>.
# generate -> replay succeeds (with the contact columns), also with --imu's columns; a malformed
# log exits 2 naming its line; a missing column, or some but not all wrench columns, exits 2 naming it; a log that moves
# during the offset window exits 1 saying so, unless the configuration tares the sensor;
# excite -> generate --trajectory excitation -> identify round trip, a log without rotation
# exits 3; identify-servo recovers a simulated robot's loop and replay uses it; bad options fail. The exit-code table and the messages: cli_contract_test.sh.
set -u
loadcomp=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }

"$loadcomp" generate --trajectory sinusoid --seconds 2 --rate 500 --flip-sign-every 300 \
  --seed 3 --out "$dir/log.csv" || fail "generate exited $?"
"$loadcomp" replay --in "$dir/log.csv" --out "$dir/out.csv" >"$dir/replay.out" 2>"$dir/replay.err" ||
  fail "replay exited $?: $(cat "$dir/replay.err")"
[ "$(wc -l <"$dir/out.csv")" -eq 1001 ] || fail "expected 1001 output lines"
grep -q "rows written     1000" "$dir/replay.out" || fail "summary: $(cat "$dir/replay.out")"
[ -s "$dir/replay.err" ] && fail "diagnostics of a clean replay: $(cat "$dir/replay.err")"
grep -qi nan "$dir/out.csv" && fail "NaN in the output"
head -n 1 "$dir/out.csv" | grep -q ",contact_fx,.*,human_tz,saturated,offset_ready$" ||
  fail "contact columns missing: $(head -n 1 "$dir/out.csv")"
grep -q "offset known at t = " "$dir/replay.out" || fail "no offset: $(cat "$dir/replay.out")"

# A malformed row on file line 5.
{ head -n 4 "$dir/log.csv"; echo "0.008,0.5,abc,0.4,1,0,0,0$(printf ',0%.0s' $(seq 24))";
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

# Some but not all wrench columns (no tz, the last F/T column).
cut -d, -f1-25,27- "$dir/log.csv" >"$dir/no_tz.csv"
"$loadcomp" replay --in "$dir/no_tz.csv" --out "$dir/no_tz_out.csv" 2>"$dir/no_tz.err"
rc=$?
[ $rc -eq 2 ] || fail "partial wrench columns exited $rc, expected 2"
grep -q "column 'tz'" "$dir/no_tz.err" || fail "stderr lacks the column: $(cat "$dir/no_tz.err")"

# Motion from the first row: offset estimation refuses, a tare is accepted.
# generate --imu: the IMU columns follow the pose columns, and replay reads the log.
"$loadcomp" generate --seconds 2 --imu --out "$dir/imu.csv" >/dev/null || fail "generate --imu exited $?"
head -n 1 "$dir/imu.csv" | grep -q "^t,px,py,pz,qw,qx,qy,qz,imu_gx,imu_gy,imu_gz,imu_ax,imu_ay,imu_az,true_vx," ||
  fail "generate --imu header: $(head -n 1 "$dir/imu.csv")"
awk -F, 'NR == 2 && ($14 < 9.6 || $14 > 10.1) { exit 1 }' "$dir/imu.csv" ||
  fail "generate --imu at rest: imu_az not +9.81 + bias: $(sed -n 2p "$dir/imu.csv")"
"$loadcomp" replay --in "$dir/imu.csv" --out "$dir/imu_out.csv" >/dev/null 2>&1 ||
  fail "replay of a log with IMU columns exited $?"
head -n 1 "$dir/log.csv" | grep -q imu_ && fail "IMU columns without --imu"

"$loadcomp" generate --trajectory sinusoid --seconds 1 --rest 0 --out "$dir/moving.csv" 2>/dev/null ||
  fail "generate --rest 0 exited $?"
"$loadcomp" replay --in "$dir/moving.csv" --out "$dir/moving_out.csv" 2>"$dir/moving.err"
rc=$?
[ $rc -eq 1 ] || fail "moving offset window exited $rc, expected 1"
grep -q "needs the robot at rest.*exceeded contact.offset.max_" "$dir/moving.err" ||
  fail "unclear refusal: $(cat "$dir/moving.err")"
[ -e "$dir/moving_out.csv" ] && fail "partial output left behind"
printf 'contact:\n  offset: {mode: tare}\n' >"$dir/tare.yaml"
"$loadcomp" replay --config "$dir/tare.yaml" --in "$dir/moving.csv" --out "$dir/moving_out.csv" \
  2>/dev/null || fail "tared replay exited $?"

# A configuration file: the repository's default one works, an invalid one fails with 5.
config="$(dirname "$0")/../../config/default.yaml"
"$loadcomp" replay --config "$config" --in "$dir/log.csv" --out "$dir/out_cfg.csv" 2>/dev/null ||
  fail "replay with $config exited $?"
printf 'differentiator:\n  bogus: 1\n' >"$dir/bad.yaml"
"$loadcomp" replay --config "$dir/bad.yaml" --in "$dir/log.csv" --out "$dir/x.csv" 2>/dev/null
rc=$?
[ $rc -eq 5 ] || fail "invalid configuration exited $rc, expected 5"

# Identification round trip: excite -> generate (the same trajectory, simulated) -> identify
# writes a load section that a configuration accepts; without rotation identify exits 3.
"$loadcomp" excite --seconds 12 --out "$dir/traj.csv" >"$dir/excite.out" || fail "excite exited $?"
[ "$(wc -l <"$dir/traj.csv")" -eq 6002 ] || fail "expected 6002 trajectory lines"
head -n 1 "$dir/traj.csv" | grep -q "^t,px,py,pz,qw,qx,qy,qz,vx," || fail "excite header: $(head -n 1 "$dir/traj.csv")"
grep -q "condition number" "$dir/excite.out" || fail "excite summary: $(cat "$dir/excite.out")"
"$loadcomp" generate --trajectory excitation --seconds 13 --rest 1 --out "$dir/ident.csv" 2>/dev/null ||
  fail "generate --trajectory excitation exited $?"
"$loadcomp" identify --in "$dir/ident.csv" --out "$dir/load.yaml" >"$dir/identify.out" 2>&1 ||
  fail "identify exited $?: $(cat "$dir/identify.out")"
grep -q "^  mass: 1.04" "$dir/load.yaml" || fail "identified mass: $(cat "$dir/load.yaml")"
"$loadcomp" identify --json --in "$dir/ident.csv" --out "$dir/load_json.yaml" >"$dir/identify.json" \
  2>"$dir/identify.err" || fail "identify --json exited $?: $(cat "$dir/identify.err")"
python3 - "$dir/identify.json" <<'PY' || fail "identify --json: $(cat "$dir/identify.json")"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["command"] == "identify" and d["ok"] is True and d["out"].endswith("load_json.yaml"), d
assert abs(d["mass"] - 1.042) < 0.02 and d["mass_std"] > 0, d
assert len(d["com"]) == 3 and len(d["inertia_com"]) == 6 and len(d["inertia_com_std"]) == 6, d
assert d["variance_factor"] > 0 and d["condition_number"] > 1, d
PY
cmp -s "$dir/load.yaml" "$dir/load_json.yaml" || fail "--json changed the load section written"
# The same log in ms and mm, read with --time-unit and --position-unit: the same load.
python3 - "$dir/ident.csv" "$dir/ident_ms_mm.csv" <<'PY' || fail "writing the ms/mm log"
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
header = rows[0]
scale = {name: 1e3 for name in ("t", "px", "py", "pz")}
with open(sys.argv[2], "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(header)
    for r in rows[1:]:
        w.writerow([repr(float(x) * scale.get(n, 1.0)) for n, x in zip(header, r)])
PY
"$loadcomp" identify --json --time-unit ms --position-unit mm --in "$dir/ident_ms_mm.csv" \
  --out "$dir/load_ms_mm.yaml" >"$dir/identify_ms_mm.json" 2>"$dir/identify_ms_mm.err" ||
  fail "identify --time-unit ms --position-unit mm exited $?: $(cat "$dir/identify_ms_mm.err")"
python3 - "$dir/identify.json" "$dir/identify_ms_mm.json" <<'PY' || fail "units: $(cat "$dir/identify_ms_mm.json")"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert b["ok"] is True, b
assert abs(a["mass"] - b["mass"]) < 1e-9 * a["mass"], (a["mass"], b["mass"])
assert all(abs(x - y) < 1e-9 for x, y in zip(a["com"], b["com"])), (a["com"], b["com"])
PY
grep -Eq "^  variance factor [0-9.e+-]+ = residual variance / weights' sigma\^2: the residuals" \
  "$dir/identify.out" || fail "variance factor unexplained: $(cat "$dir/identify.out")"
# The sensor's noise sets the weights: by default measured on the log's first rest; given, ten
# times a σ on every component leaves the fit and its σ as they are and divides the variance
# factor by 100.
python3 - "$dir/identify.json" <<'PY' || fail "identify's weights: $(cat "$dir/identify.json")"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["reading_std_source"].startswith("the rest window 0 .. "), d
assert all(abs(s / n - 1) < 0.2 for s, n in zip(d["reading_std"], [0.035] * 3 + [8.9e-4] * 3)), d
PY
"$loadcomp" identify --json --reading-std 0.0350 0.0350 0.0350 8.9e-4 8.9e-4 8.9e-4 --in "$dir/ident.csv" \
  --out "$dir/load_given.yaml" >"$dir/identify_given.json" || fail "identify --reading-std exited $?"
"$loadcomp" identify --json --reading-std 0.350 0.350 0.350 8.9e-3 8.9e-3 8.9e-3 --in "$dir/ident.csv" \
  --out "$dir/load_noisy.yaml" >"$dir/identify_noisy.json" || fail "identify --reading-std exited $?"
python3 - "$dir/identify_given.json" "$dir/identify_noisy.json" <<'PY' || fail "--reading-std: $(cat "$dir/identify_noisy.json")"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert b["reading_std"] == [0.350] * 3 + [8.9e-3] * 3, b
assert a["reading_std"] == [0.0350] * 3 + [8.9e-4] * 3 and a["reading_std_source"] == "--reading-std", a
assert abs(b["variance_factor"] * 100 / a["variance_factor"] - 1) < 1e-6, (a, b)
assert abs(b["mass"] / a["mass"] - 1) < 1e-9 and abs(b["mass_std"] / a["mass_std"] - 1) < 1e-6, (a, b)
PY
"$loadcomp" identify --reading-std 0.1 0.1 0 1e-3 1e-3 1e-3 --in "$dir/ident.csv" --out "$dir/x.yaml" \
  >/dev/null 2>&1
rc=$?
[ $rc -eq 4 ] || fail "--reading-std with a zero exited $rc, expected 4"
"$loadcomp" replay --config "$dir/load.yaml" --in "$dir/log.csv" --out "$dir/out_ident.csv" 2>/dev/null ||
  fail "replay with the identified load exited $?"
awk -F, -v OFS=, 'NR > 1 { $5 = 0; $6 = 1; $7 = 0; $8 = 0 } 1' "$dir/ident.csv" >"$dir/no_rotation.csv"
"$loadcomp" identify --in "$dir/no_rotation.csv" --out "$dir/no_rotation.yaml" >"$dir/no_rotation.out" 2>&1
rc=$?
[ $rc -eq 3 ] || fail "a log without rotation exited $rc, expected 3"
grep -q "BADLY CONDITIONED" "$dir/no_rotation.out" || fail "unclear refusal: $(cat "$dir/no_rotation.out")"
"$loadcomp" identify --json --in "$dir/no_rotation.csv" --out "$dir/no_rotation.yaml" \
  >"$dir/no_rotation.json" 2>/dev/null
rc=$?
[ $rc -eq 3 ] || fail "identify --json of a log without rotation exited $rc, expected 3"
python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); assert d["ok"] is False and d["out"] is None, d' \
  "$dir/no_rotation.json" || fail "identify --json refusal: $(cat "$dir/no_rotation.json")"
[ -e "$dir/no_rotation.yaml" ] && fail "a load written for a badly conditioned log"

# identify-servo: a 12 Hz critically damped robot that starts toward each reference 2 cycles
# (4 ms) after it was sent, logged in ms and mm; the fit recovers it and replay reads the
# written section with the log's ref_* columns.
python3 - "$dir/servo.csv" <<'PY' || fail "writing the servo log"
import math, sys
dt, h, wn, late = 0.002, 0.0001, 2 * math.pi * 12.0, 2
ref = lambda t: [0.5 + 0.08 * math.sin(2.1 * t) + 0.02 * math.sin(7.3 * t), 0.05 * math.sin(3.4 * t), 0.4]
p = ref(0.0); v = [0.0, 0.0, 0.0]
with open(sys.argv[1], "w") as f:
    f.write("t,px,py,pz,qw,qx,qy,qz,ref_px,ref_py,ref_pz,ref_qw,ref_qx,ref_qy,ref_qz\n")
    for k in range(3000):
        t = k * dt
        r = ref(t)
        f.write("%.6f,%s,1,0,0,0,%s,1,0,0,0\n" % (1e3 * t, ",".join("%.9f" % (1e3 * x) for x in p),
                                                  ",".join("%.9f" % (1e3 * x) for x in r)))
        a, b = ref(t - (late + 1) * dt), ref(t - late * dt)
        for j in range(int(round(dt / h))):
            s = (j + 0.5) * h / dt
            u = [a[i] + s * (b[i] - a[i]) for i in range(3)]
            for i in range(3):
                v[i] += h * (wn * wn * (u[i] - p[i]) - 2 * wn * v[i])
                p[i] += h * v[i]
PY
"$loadcomp" identify-servo --json --time-unit ms --position-unit mm --in "$dir/servo.csv" \
  --out "$dir/servo.yaml" >"$dir/servo.json" 2>"$dir/servo.err" ||
  fail "identify-servo exited $?: $(cat "$dir/servo.err")"
python3 - "$dir/servo.json" <<'PY' || fail "identify-servo --json: $(cat "$dir/servo.json")"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["command"] == "identify-servo" and d["ok"] is True and d["out"].endswith("servo.yaml"), d
assert abs(d["natural_frequency_hz"] - 12.0) < 0.6, d
assert abs(d["damping_ratio"] - 1.0) < 0.05, d
assert abs(d["delay_s"] - 0.004) < 0.0005, d
assert d["position_rms_m"] < 0.1 * d["default_position_rms_m"], d
PY
"$loadcomp" replay --config "$dir/servo.yaml" --time-unit ms --position-unit mm \
  --in "$dir/servo.csv" --out "$dir/servo_out.csv" >"$dir/servo_replay.out" 2>&1 ||
  fail "replay with the servo section exited $?: $(cat "$dir/servo_replay.out")"
grep -q "ref_\* columns into the servo model; 0 rows" "$dir/servo_replay.out" ||
  fail "replay did not use the references: $(cat "$dir/servo_replay.out")"
"$loadcomp" replay --config "$dir/servo.yaml" --in "$dir/log.csv" --out "$dir/x.csv" 2>"$dir/x.err"
[ $? -eq 2 ] || fail "replay with the servo section of a log without ref_* did not exit 2"
grep -q "differentiator.servo.enabled" "$dir/x.err" || fail "no reason: $(cat "$dir/x.err")"

"$loadcomp" generate --rate 0 --out "$dir/x.csv" 2>/dev/null && fail "rate 0 accepted"
"$loadcomp" generate --trajectory circle --out "$dir/x.csv" 2>/dev/null && fail "bad trajectory accepted"
echo "cli_test: OK"
