#!/usr/bin/env bash
# Services that find no peers start again with new DDS participants (their recovery from the
# start-up stall of Fast DDS 2.9.1, DEPLOY "DDS Security"), twice as late each time, and the
# experiment they then run is the in-process one: a reward service alone on its store, then a
# policy service and a programmed expert with no worker, then the worker. The stall itself
# cannot be caused on demand; what is checked is that the replacements happen, back off, and
# lose nothing (the store is reopened and replayed, the sender pins follow the new participants,
# every rating is stored once). The expert's own rejoin when no reward service reads it:
# ExpertClientTest.RejoinsWhileNoRewardServiceReadsItsRatingsAndStaysOnceOneDoes.
source "$(dirname "$0")/lib.sh" "$@"
CFG="$SRC/configs/via1_budget10.txtpb"
"$BIN/arl" experiment "$CFG" --out "$WORK/ref" --no-progress > /dev/null
E=late-peers
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --store "$WORK/run/store" \
  --replace-after 1
wait_for "$WORK/reward.log" "no policy service matched within 1 s: starting again" 20
wait_for "$WORK/reward.log" "no policy service matched within 2 s: starting again" 20
start policy "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --out "$WORK/run" \
  --no-progress --replace-after 1 --startup-timeout 60
start expert "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $E "$CFG" \
  --replace-after 1
wait_for "$WORK/policy.log" "no rollout worker appeared within 1 s: starting again" 20
wait_for "$WORK/policy.log" "no rollout worker appeared within 2 s: starting again" 20
kill -0 "$PID_policy" 2> /dev/null || fail "arl-policy ended while waiting for its peers"
start w1 "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
wait "$PID_policy" || fail "arl-policy failed after its peers arrived"
same_summary "$WORK/ref/summary.json" "$WORK/run/summary.json"
cmp "$WORK/ref/queries-1.csv" "$WORK/run/queries-1.csv" || fail "queries-1.csv differs"
python3 "$SRC/tests/integration/store_check.py" "$WORK/run/store/experiment.sqlite" \
  "$WORK/run/queries-1.csv" || fail "the store does not hold each rating once"
policy=$(grep -c 'starting again with a new participant' "$WORK/policy.log")
reward=$(grep -c 'starting again with a new participant' "$WORK/reward.log")
echo "late_peers: reward service started again $reward time(s), policy $policy time(s); result = in-process"
