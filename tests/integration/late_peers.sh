#!/usr/bin/env bash
# A policy service and a programmed expert that find no peers start again with new DDS
# participants (their recovery from the start-up stall of Fast DDS 2.9.1, DEPLOY "DDS
# Security"), twice as late each time, and the experiment they then run with peers started
# later is the in-process one. The stall itself cannot be caused on demand; what is checked is
# that the replacement happens, backs off, and loses nothing (the store is reopened, the sender
# pins follow the new participants, the expert's ratings reach the reward service once).
source "$(dirname "$0")/lib.sh" "$@"
CFG="$SRC/configs/via1_budget10.txtpb"
"$BIN/arl" experiment "$CFG" --out "$WORK/ref" --no-progress > /dev/null
E=late-peers
start policy "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --out "$WORK/run" \
  --no-progress --replace-after 1 --startup-timeout 60
start expert "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $E "$CFG" \
  --replace-after 1
# Policy: new participants after 1 s and 1 + 2 s; the expert after 1 s and 1 + 2 s.
wait_for "$WORK/policy.log" "no rollout worker appeared within 1 s: starting again" 20
wait_for "$WORK/policy.log" "no rollout worker appeared within 2 s: starting again" 20
wait_for "$WORK/expert.log" "no reward service read ratings for [0-9]* s: rejoining" 20
[ "$(grep -c 'rejoining with a new participant' "$WORK/expert.log")" -ge 2 ] ||
  wait_for "$WORK/expert.log" "no reward service read ratings for [2-9] s: rejoining" 20
kill -0 "$PID_policy" 2> /dev/null || fail "arl-policy ended while waiting for its peers"
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --store "$WORK/run/store"
start w1 "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
wait "$PID_policy" || fail "arl-policy failed after its peers arrived"
same_summary "$WORK/ref/summary.json" "$WORK/run/summary.json"
cmp "$WORK/ref/queries-1.csv" "$WORK/run/queries-1.csv" || fail "queries-1.csv differs"
python3 "$SRC/tests/integration/store_check.py" "$WORK/run/store/experiment.sqlite" \
  "$WORK/run/queries-1.csv" || fail "the store does not hold each rating once"
restarts=$(grep -c 'starting again with a new participant' "$WORK/policy.log")
rejoins=$(grep -c 'rejoining with a new participant' "$WORK/expert.log")
echo "late_peers: policy started again $restarts time(s), expert rejoined $rejoins time(s); result = in-process"
