#!/bin/sh
# `loadcomp run` against `loadcomp emulate` on 127.0.0.1, as a user starts them:
# run_emulate_test.sh <path to loadcomp> <scratch dir> [kuka_rsi | abb_egm]. Checks the exit
# codes, the messages, that `loadcomp replay` reads the recording, and the errors of a cell
# without a robot or a sensor.
set -u
loadcomp=$1
dir=$2
robot=${3:-kuka_rsi}
rm -rf "$dir" && mkdir -p "$dir" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }

# Ports of this run only (so that parallel runs do not meet).
robot_port=$((20000 + $$ % 20000))
sensor_port=$((robot_port + 1))
if [ "$robot" = abb_egm ]; then
  robot_keys="type: abb_egm, address: 127.0.0.1, port: $robot_port, connect_timeout: 0.5"
  # EGM: the controller ends the session \CommTimeout (1 s) after loadcomp's last reply.
  emulate_duration=7
  emulate_end='^emulate: EGM error 41822: No data from the UdpUc device for 1 s (\\CommTimeout), caught by the RAPID program: EGM ended with EGM_STOP_HOLD$'
  unanswered='EGM error 41822: No data from the UdpUc device for 1 s (\CommTimeout): no EgmSensor ever came'
else
  robot_keys="type: kuka_rsi, address: 127.0.0.1, port: $robot_port, stop_tag: Stop, connect_timeout: 0.5"
  emulate_duration=6
  emulate_end='^emulate: stop requested by the reply'
  unanswered='RSI stopped the robot after 10 late replies (Timeout 10)'
fi
cat >"$dir/cell.yaml" <<EOF
rate: 250
flange_to_sensor: {translation: [0, 0, 0.03]}
drivers:
  robot: {$robot_keys}
  sensor: {type: ati_netft, address: 127.0.0.1, port: $sensor_port, counts_per_force: 1000000,
           counts_per_torque: 1000000}
EOF

# Both ask for SCHED_FIFO (granted to root, else refused and said); the emulated controller
# tolerates 1000 late replies, not 100, on a machine shared with builds.
timeout 60 "$loadcomp" run --config "$dir/cell.yaml" --duration 4 --record "$dir/run.csv" \
  >"$dir/run.out" 2>&1 &
run=$!
sleep 0.3
timeout 60 "$loadcomp" emulate --config "$dir/cell.yaml" --duration $emulate_duration --timeout 1000 \
  >"$dir/emulate.out" 2>&1
emulate_rc=$?
wait $run
run_rc=$?
[ $run_rc -eq 0 ] || fail "run exited $run_rc: $(cat "$dir/run.out")"
[ $emulate_rc -eq 0 ] || fail "emulate exited $emulate_rc: $(cat "$dir/emulate.out")"
grep -q '^run: completed: duration of 4 s reached$' "$dir/run.out" || fail "$(cat "$dir/run.out")"
grep -q '\] motion enabled$' "$dir/run.out" || fail "no 'motion enabled' in $(cat "$dir/run.out")"
grep -Eq 'latency \(robot datagram in -> reply out\) median [0-9.]+ us, p99 [0-9.]+ us' \
  "$dir/run.out" || fail "no latency line in $(cat "$dir/run.out")"
grep -q "$emulate_end" "$dir/emulate.out" || fail "$(cat "$dir/emulate.out")"
rows=$(($(wc -l <"$dir/run.csv") - 1))
[ $rows -gt 900 ] || fail "the recording has $rows rows"
"$loadcomp" replay --config "$dir/cell.yaml" --in "$dir/run.csv" --out "$dir/replay.csv" \
  >/dev/null 2>"$dir/replay.err" || fail "replay of the recording: $(cat "$dir/replay.err")"

# No robot: the run ends after connect_timeout with the reason, exit 1.
timeout 30 "$loadcomp" run --config "$dir/cell.yaml" --no-realtime >"$dir/alone.out" 2>&1
rc=$?
[ $rc -eq 1 ] || fail "run without a robot exited $rc: $(cat "$dir/alone.out")"
grep -q 'run: robot never connected: no datagram from the robot within 0.5 s' "$dir/alone.out" ||
  fail "$(cat "$dir/alone.out")"

# Nobody answering the emulated robot: RSI stops it after Timeout late replies, EGM after
# \CommTimeout; exit 1.
timeout 30 "$loadcomp" emulate --config "$dir/cell.yaml" --duration 3 --timeout 10 --no-realtime \
  >"$dir/unanswered.out" 2>&1
rc=$?
[ $rc -eq 1 ] || fail "emulate without loadcomp exited $rc: $(cat "$dir/unanswered.out")"
grep -qF "$unanswered" "$dir/unanswered.out" ||
  fail "$(cat "$dir/unanswered.out")"

# A configuration without drivers: named in the message, exit 5 (invalid configuration).
printf 'rate: 250\n' >"$dir/nodrivers.yaml"
"$loadcomp" run --config "$dir/nodrivers.yaml" >/dev/null 2>"$dir/nodrivers.err"
rc=$?
[ $rc -eq 5 ] || fail "run without drivers exited $rc, expected 5"
grep -q 'drivers.robot: missing' "$dir/nodrivers.err" || fail "$(cat "$dir/nodrivers.err")"
exit 0
