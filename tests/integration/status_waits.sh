#!/usr/bin/env bash
# `arl status` names what an experiment waits for: no expert connected while a query is
# pending, the reward service down after kill -9; a reward service restarted on its store and
# an expert joining late then finish the experiment with the uninterrupted result, and
# `arl status --stores` lists it as finished. Under `arl run`, a person's client leaving does not
# end the run: it says so and waits, and an expert started by hand finishes it; its own
# programmed expert killed is started again.
source "$(dirname "$0")/lib.sh" "$@"
CFG="$SRC/configs/via1_budget10.txtpb"
"$BIN/arl" experiment "$CFG" --out "$WORK/ref" --no-progress > /dev/null
E=status-test
status_until() {  # PATTERN SECONDS: polls arl status until its output matches
  local deadline=$(( $(date +%s) + $2 ))
  until "$BIN/arl" status --domain $DOMAIN --wait 0.4 > "$WORK/status.txt" 2>&1 &&
        grep -q "$1" "$WORK/status.txt"; do
    [ "$(date +%s)" -lt "$deadline" ] || { cat "$WORK/status.txt"; fail "status never said '$1'"; }
  done
}
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --store "$WORK/run/store"
start w1 "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
start policy "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --out "$WORK/run" \
  --no-progress --reward-timeout 2
status_until "waiting for: a query pending for [0-9]* s, no expert connected" 30
echo "status: $(grep 'waiting for' "$WORK/status.txt")"
kill -9 "$PID_reward"
status_until "waiting for: reward service down" 30
echo "status after kill -9 of arl-reward: $(grep 'waiting for' "$WORK/status.txt")"
start reward2 "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --store "$WORK/run/store"
start expert "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $E "$CFG"
wait "$PID_policy" || fail "arl-policy failed"
same_summary "$WORK/ref/summary.json" "$WORK/run/summary.json"
"$BIN/arl" status --domain $DOMAIN --wait 0.2 --stores "$WORK/run" > "$WORK/stores.txt"
grep -q "experiment $E .* finished: 400 rollouts" "$WORK/stores.txt" ||
  { cat "$WORK/stores.txt"; fail "arl status --stores does not list the finished experiment"; }

# Under arl run: a person's client leaves (kill -9 of the rating page), the run waits and says so,
# and an expert started by hand finishes it.
E2=leave-test
"$BIN/arl" run "$CFG" --domain $DOMAIN --experiment $E2 --out "$WORK/left" --no-progress \
  --expert web --listen 127.0.0.1:0 > "$WORK/left.log" 2>&1 &
ARL=$!
PIDS+=("$ARL")
expert_of() {  # ARL_PID: the arl-expert child of that arl run, once there
  local deadline=$(( $(date +%s) + 30 )) ex
  until ex=$(pgrep -P "$1" -x arl-expert); do
    [ "$(date +%s)" -lt "$deadline" ] || fail "arl run started no expert"
    sleep 0.01
  done
  echo "$ex"
}
kill -9 "$(expert_of $ARL)"
wait_for "$WORK/left.log" "the expert left" 20
sleep 1
kill -0 $ARL 2>/dev/null || fail "arl run ended when the expert left"
start expert2 "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $E2 "$CFG"
wait $ARL || fail "arl run failed after the expert left"
same_summary "$WORK/ref/summary.json" "$WORK/left/summary.json"

# Under arl run, its own programmed expert killed (kill -9) is started again like a service, and
# the run finishes by itself with the uninterrupted result (issue 21, item 3).
E3=restart-test
"$BIN/arl" run "$CFG" --domain $DOMAIN --experiment $E3 --out "$WORK/again" --no-progress \
  > "$WORK/again.log" 2>&1 &
ARL=$!
PIDS+=("$ARL")
kill -9 "$(expert_of $ARL)"
wait $ARL || { tail "$WORK/again.log"; fail "arl run failed after its programmed expert was killed"; }
grep -q "the programmed expert exited (signal 9); restarting it" "$WORK/again.log" ||
  { tail "$WORK/again.log"; fail "arl run did not restart its programmed expert"; }
same_summary "$WORK/ref/summary.json" "$WORK/again/summary.json"
echo "status_waits: 4 passed, 0 failed"
