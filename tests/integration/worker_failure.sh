#!/usr/bin/env bash
# kill -9 one of three workers in the middle of an iteration: the experiment completes, no
# episode is lost or counted twice, and the result equals the in-process one. Then a worker
# that joins mid-experiment gets work.
source "$(dirname "$0")/lib.sh" "$@"
CFG="$SRC/configs/five_link_pi.txtpb"
LONG="total_rollouts: 1200"
"$BIN/arl" experiment "$CFG" --set "$LONG" --out "$WORK/inproc" --no-progress > /dev/null

E=kill-test
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG"
start expert "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $E "$CFG"
for w in 1 2 3; do start w$w "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w$w; done
start policy "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$LONG" \
  --out "$WORK/killed" --min-workers 3 --no-progress
# Kill once the experiment is well under way (iteration 5 of 60 done).
deadline=$(( $(date +%s) + 60 ))
until "$BIN/arl" status --domain $DOMAIN --wait 0.3 > "$WORK/status.log" 2>&1 &&
  grep "experiment $E" "$WORK/status.log" | grep -qE "iteration ([5-9]|[1-9][0-9])"; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the experiment did not get going"
done
kill -0 "$PID_policy" 2>/dev/null || fail "the experiment ended before the kill"
kill -9 "$PID_w2"
wait "$PID_policy" || { cat "$WORK/policy.log"; fail "arl-policy failed after a worker was killed"; }
grep -q "worker $E-w2 lost" "$WORK/policy.log" || { cat "$WORK/policy.log"; fail "loss not noticed"; }
same_summary "$WORK/inproc/summary.json" "$WORK/killed/summary.json"
cmp "$WORK/inproc/seed-1.csv" "$WORK/killed/seed-1.csv" || fail "CSV differs after the kill"
r=$(json_get "$WORK/killed/summary.json" "['rollouts']")
[ "$r" = 1200 ] || fail "rollouts $r != 1200"

# A worker that joins later gets work.
E=join-test
start reward2 "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG"
start expert2 "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $E "$CFG"
start j1 "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
start policy2 "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --out "$WORK/joined" \
  --no-progress --set "$LONG"
deadline=$(( $(date +%s) + 60 ))
until "$BIN/arl" status --domain $DOMAIN --wait 0.3 > "$WORK/status.log" 2>&1 &&
  grep "experiment $E" "$WORK/status.log" | grep -qE "iteration ([2-9]|[1-9][0-9])"; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the second experiment did not get going"
done
start j2 "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w2 --experiment $E
wait "$PID_policy2" || { cat "$WORK/policy2.log"; fail "arl-policy failed with a joining worker"; }
kill -TERM "$PID_j2"; wait "$PID_j2" || true
n=$(sed -n 's/.*executed \([0-9]*\) rollouts.*/\1/p' "$WORK/j2.log")
[ -n "$n" ] && [ "$n" -gt 0 ] || { cat "$WORK/j2.log"; fail "the late worker got no work"; }
same_summary "$WORK/inproc/summary.json" "$WORK/joined/summary.json"
echo "worker_failure: 2 passed, 0 failed"
