#!/usr/bin/env bash
# A demonstration on the hardware bridge: while the programmed expert rates a five-link
# experiment whose only worker is arl-hw-bridge (driving arl-sim-robot), a terminal client asks
# for episode 3 again (`d 3`); the bridge's robot executes it once more (the robot's count is the
# experiment's rollouts plus one), the client gets the fresh trajectory from that bridge, and the
# experiment's summary equals the in-process run's. The programmed expert starts once the
# demonstration has arrived: until then the experiment waits at its first query, so it cannot end
# before the client has joined, however slow discovery is.
source "$(dirname "$0")/lib.sh" "$@"
CFG="$SRC/configs/five_link_pi.txtpb"
SHORT="total_rollouts: 200"
E=hw-demo
"$BIN/arl" experiment "$CFG" --set "$SHORT" --out "$WORK/inproc" --no-progress > /dev/null
start robot "$BIN/arl-sim-robot" --port 0 --port-file "$WORK/robot.port"
wait_for "$WORK/robot.port" "[0-9]" 10
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --set "$SHORT"
start bridge "$BIN/arl-hw-bridge" --domain $DOMAIN --worker-id $E-hw --experiment $E \
  --robot 127.0.0.1:$(cat "$WORK/robot.port") --step-timeout-ms 1000
mkfifo "$WORK/tty.in"
exec 3<> "$WORK/tty.in"  # read-write: opening a FIFO this way does not wait for the other end
# Not through start(): an asynchronous command's stdin is /dev/null unless redirected on it.
( trap - EXIT; exec "$BIN/arl-expert" tty --domain $DOMAIN --experiment $E --expert-id hana ) \
  <&3 > "$WORK/tty.log" 2>&1 &
PIDS+=("$!")
start policy "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SHORT" \
  --out "$WORK/run" --no-progress
# Until episode 3 has run, the policy service answers that it does not know it yet: ask again
# after each answer, and stop at the first that arrives (each one is a rollout of the robot).
answers() { grep -cE "Demonstration of episode 3 (arrived|refused|failed)|Demonstration not asked" "$WORK/tty.log" || true; }
deadline=$(( $(date +%s) + 60 ))
until grep -q "Demonstration of episode 3 arrived" "$WORK/tty.log"; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "no demonstration of episode 3 arrived"
  kill -0 "$PID_policy" 2> /dev/null || fail "the experiment ended with no expert to rate it"
  n=$(answers)
  echo "d 3" >&3
  until [ "$(answers)" -gt "$n" ]; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "no answer to a demonstration request"
    sleep 0.05
  done
done
grep -q "Demonstration of episode 3 arrived: re-executed on $E-hw, [0-9]* frames" "$WORK/tty.log" ||
  fail "the demonstration did not come from the bridge: $(grep 'episode 3' "$WORK/tty.log" | tail -3)"
[ -e "$WORK/run/summary.json" ] && fail "the experiment ended before its expert joined"
start expert "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $E "$CFG" --set "$SHORT"
wait "$PID_policy" || fail "arl-policy failed"
same_summary "$WORK/inproc/summary.json" "$WORK/run/summary.json"
cmp "$WORK/inproc/seed-1.csv" "$WORK/run/seed-1.csv" || fail "CSV differs after the demonstration"
exec 3>&-
kill -TERM "$PID_bridge" "$PID_robot"; sleep 0.7
grep -q "executed 201 rollouts" "$WORK/robot.log" ||
  fail "the robot did not run the demonstration once: $(grep executed "$WORK/robot.log")"
echo "hw_demo: passed (the robot repeated episode 3; summary identical to the in-process run)"
