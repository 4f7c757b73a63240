#!/usr/bin/env bash
# The hardware bridge end to end: arl-hw-bridge (a WORKER_HARDWARE rollout worker) driving the
# reference robot adapter arl-sim-robot over TCP on loopback gives the five-link experiment the
# in-process runner gives (summary and CSVs identical); and every fault ends in a retry or a
# clear error, never a hang: a dropped connection and a stalled step mid-run are retried and
# the result is unchanged; a trajectory beyond the declared velocity limit is refused with the
# reason before anything moves; a signal, `arl estop`, the rating page, the terminal client and
# an interrupted policy service each stop the robot.
source "$(dirname "$0")/lib.sh" "$@"
CFG="$SRC/configs/five_link_pi.txtpb"
SHORT="total_rollouts: 200"
"$BIN/arl" experiment "$CFG" --set "$SHORT" --out "$WORK/inproc" --no-progress > /dev/null

# run_bridge NAME ROBOT_ARGS...: one experiment over DDS whose only worker is the bridge.
run_bridge() {
  local name=$1; shift
  local e="hw-$name"
  rm -f "$WORK/$name.port"
  start robot-$name "$BIN/arl-sim-robot" --port 0 --port-file "$WORK/$name.port" "$@"
  wait_for "$WORK/$name.port" "[0-9]" 10
  local port; port=$(cat "$WORK/$name.port")
  start reward-$name "$BIN/arl-reward" --domain $DOMAIN --experiment $e "$CFG" --set "$SHORT"
  start expert-$name "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $e "$CFG" --set "$SHORT"
  start bridge-$name "$BIN/arl-hw-bridge" --domain $DOMAIN --worker-id $e-hw --experiment $e \
    --robot 127.0.0.1:$port --step-timeout-ms 1000
  # timeout: a hung run fails the test instead of hanging it.
  timeout 240 "$BIN/arl-policy" --domain $DOMAIN --experiment $e "$CFG" --set "$SHORT" \
    --out "$WORK/$name" --min-workers 1 --no-progress > "$WORK/policy-$name.log" 2>&1
}
# stop_run NAME: ends the run's reward and expert services (the robot and bridge stay up).
stop_run() {
  local n=${1//-/_}
  eval "kill \$PID_reward_$n \$PID_expert_$n" 2>/dev/null || true
}

run_bridge clean || fail "arl-policy failed through the bridge"
same_summary "$WORK/inproc/summary.json" "$WORK/clean/summary.json"
cmp "$WORK/inproc/seed-1.csv" "$WORK/clean/seed-1.csv" || fail "CSV differs through the bridge"
cmp "$WORK/inproc/queries-1.csv" "$WORK/clean/queries-1.csv" || fail "queries differ through the bridge"
stop_run clean

# Faults mid-run: the connection drops in episode 37, episode 81 stalls (no report at all).
run_bridge faults --drop-at-episode 37 --stall-at-episode 81 || fail "arl-policy failed with faults"
same_summary "$WORK/inproc/summary.json" "$WORK/faults/summary.json"
cmp "$WORK/inproc/seed-1.csv" "$WORK/faults/seed-1.csv" || fail "CSV differs after the faults"
grep -q "episode 37: the peer closed the connection; reconnecting" "$WORK/bridge-faults.log" ||
  fail "the dropped connection was not reported and retried"
grep -q "episode 81: the robot reported nothing for 1000 ms" "$WORK/bridge-faults.log" ||
  fail "the stalled step was not detected"
stop_run faults

# A robot whose declared velocity limit every trajectory exceeds: refused before moving, the
# reason reaches the policy service, and the run ends with an error (not a hang).
if run_bridge limits --velocity-max 0.001; then fail "a run beyond the limits succeeded"; fi
grep -q "refused before moving, episode 0: velocity limit: joint" "$WORK/policy-limits.log" ||
  { cat "$WORK/policy-limits.log"; fail "the limit refusal did not name its reason"; }
kill -TERM "$PID_robot_limits"; sleep 0.5
grep -q "executed 0 rollouts" "$WORK/robot-limits.log" || fail "the robot moved despite the refusal"

# The failed run pressed the emergency stop on its way out (the policy service's button). Which
# of the iteration's refused episodes reaches its third failure first depends on the dispatch
# order (episode 1 did, once, on a loaded machine).
grep -Eq "EMERGENCY STOP: arl-policy: episode [0-9]+ failed 3 times: .*velocity limit" "$WORK/bridge-limits.log" ||
  fail "the failed run did not stop the robot"

# bridge_for NAME: a robot and a bridge of experiment hw-NAME.
bridge_for() {
  start robot-$1 "$BIN/arl-sim-robot" --port 0 --port-file "$WORK/$1.port"
  wait_for "$WORK/$1.port" "[0-9]" 10
  start bridge-$1 "$BIN/arl-hw-bridge" --domain $DOMAIN --worker-id hw-$1-hw --experiment hw-$1 \
    --robot 127.0.0.1:$(cat "$WORK/$1.port")
  wait_for "$WORK/bridge-$1.log" "connected to robot" 10
}
# SIGTERM to a bridge stops it: the emergency stop is reported and the process exits.
bridge_for sig
kill -TERM "$PID_bridge_sig"
for _ in $(seq 50); do kill -0 "$PID_bridge_sig" 2>/dev/null || break; sleep 0.1; done
kill -0 "$PID_bridge_sig" 2>/dev/null && fail "the bridge did not exit on SIGTERM"
grep -q "EMERGENCY STOP: signal" "$WORK/bridge-sig.log" || fail "no emergency stop on SIGTERM"

# `arl estop` over DDS (what the policy service or an expert client publishes): the bridge stops
# its robot and refuses every rollout from then on, with the reason.
start robot-estop "$BIN/arl-sim-robot" --port 0 --port-file "$WORK/estop.port"
wait_for "$WORK/estop.port" "[0-9]" 10
start bridge-estop "$BIN/arl-hw-bridge" --domain $DOMAIN --worker-id hw-estop-hw \
  --experiment hw-estop --robot 127.0.0.1:$(cat "$WORK/estop.port")
wait_for "$WORK/bridge-estop.log" "connected to robot" 10
# The bridge of another experiment (hw-limits) is still on the domain and may be matched first:
# `arl estop` must still wait for this experiment's bridge (it once took the first match as
# enough, exited, and the stop never reached hw-estop-hw).
kill -0 "$PID_bridge_limits" 2>/dev/null || fail "set-up: the hw-limits bridge is not running"
timeout 30 "$BIN/arl" estop --domain $DOMAIN --experiment hw-estop --reason "hand in the cell" \
  > "$WORK/estop.log" 2>&1 || fail "arl estop failed"
grep -q "heard by hw-estop-hw$" "$WORK/estop.log" || fail "arl estop did not report hw-estop-hw"
# Acknowledged: the sample is in the bridge's reader; its watcher logs it within ~10 ms.
wait_for "$WORK/bridge-estop.log" "EMERGENCY STOP: arl estop: hand in the cell" 5
grep -q "hand in the cell" "$WORK/bridge-limits.log" && fail "the stop reached another experiment"
start reward-estop "$BIN/arl-reward" --domain $DOMAIN --experiment hw-estop "$CFG" --set "$SHORT"
start expert-estop "$BIN/arl-expert" programmed --domain $DOMAIN --experiment hw-estop "$CFG" --set "$SHORT"
if timeout 120 "$BIN/arl-policy" --domain $DOMAIN --experiment hw-estop "$CFG" --set "$SHORT" \
  --out "$WORK/estop" --min-workers 1 --no-progress > "$WORK/policy-estop.log" 2>&1; then
  fail "a run after the emergency stop succeeded"
fi
grep -q "emergency stop is in force (arl estop: hand in the cell)" "$WORK/policy-estop.log" ||
  fail "rollouts after the emergency stop were not refused with the reason"
grep -q "executed 0 rollouts" <(kill -TERM "$PID_robot_estop"; sleep 0.5; cat "$WORK/robot-estop.log") ||
  fail "the robot moved after the emergency stop"
# The other buttons: the rating page (its button and `!` post /api/estop), the terminal client's
# `!`, and the policy service when its run is interrupted mid-rollout: each reaches the bridge of
# its experiment, which stops its robot and names who pressed it.
bridge_for page
start web-page "$BIN/arl-expert" web --domain $DOMAIN --experiment hw-page --expert-id olga --listen 127.0.0.1:0
wait_for "$WORK/web-page.log" "rating page for olga at http://127.0.0.1:" 30
URL=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/web-page.log")
for _ in $(seq 50); do  # until the page's participant has matched the bridge
  reply=$(curl -s -X POST --data-binary '{"reason":"arm near the operator"}' "${URL}api/estop")
  echo "$reply" | grep -q '"bridges":[1-9]' && break
  sleep 0.1
done
echo "$reply" | grep -q '"bridges":[1-9]' || fail "the page's stop reached no bridge: $reply"
wait_for "$WORK/bridge-page.log" "EMERGENCY STOP: web:olga: arm near the operator" 10

bridge_for tty
# The terminal client reads its commands from stdin; the stop waits for the bridge to match.
{ sleep 2; echo '!'; sleep 1; echo q; } |
  timeout 30 "$BIN/arl-expert" tty --domain $DOMAIN --experiment hw-tty --expert-id pavel > "$WORK/tty.log" 2>&1 ||
  { cat "$WORK/tty.log"; fail "arl-expert tty failed"; }
grep -q "EMERGENCY STOP sent: heard by [1-9][0-9]* robot bridge(s) on the domain" "$WORK/tty.log" || { cat "$WORK/tty.log"; fail "tty: no stop sent"; }
wait_for "$WORK/bridge-tty.log" "EMERGENCY STOP: tty:pavel: pressed in the terminal by pavel" 10

bridge_for pol
SLOW="total_rollouts: 400 task { five_link { time_step: 0.0004 } }"
start reward-pol "$BIN/arl-reward" --domain $DOMAIN --experiment hw-pol "$CFG" --set "$SLOW"
start expert-pol "$BIN/arl-expert" programmed --domain $DOMAIN --experiment hw-pol "$CFG" --set "$SLOW"
start policy-pol "$BIN/arl-policy" --domain $DOMAIN --experiment hw-pol "$CFG" --set "$SLOW" \
  --out "$WORK/pol" --min-workers 1 --no-progress
# Mid-rollout: once the robot has simulated for 0.3 s of CPU.
deadline=$(( $(date +%s) + 60 ))
until awk -v hz="$(getconf CLK_TCK)" '{exit (($14 + $15) / hz >= 0.3) ? 0 : 1}' "/proc/$PID_robot_pol/stat" 2>/dev/null; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the policy's robot never got busy"
  sleep 0.05
done
kill -TERM "$PID_policy_pol"
wait "$PID_policy_pol" && fail "the interrupted policy exited 0"
grep -q "emergency stop sent: heard by [1-9][0-9]* robot bridge(s)" "$WORK/policy-pol.log" ||
  { cat "$WORK/policy-pol.log"; fail "the interrupted policy sent no emergency stop"; }
wait_for "$WORK/bridge-pol.log" "EMERGENCY STOP: arl-policy: " 10
echo "hw_bridge: 6 passed, 0 failed"
