#!/usr/bin/env bash
# `arl status` says in words when the learner has stopped asking the expert, and why: a budget
# of 3 ratings over a long via-point run is spent early, and from then on the reward service's
# ModelStatus (and `arl status`) says "stopped asking since iteration K: the query budget is
# spent", K being the iteration after the last one with a query in the record.
source "$(dirname "$0")/lib.sh" "$@"
CFG="$SRC/configs/via1_budget10.txtpb"
# Long enough (300 iterations, a few seconds) for `arl status` to catch it on a fast machine.
SET='query { budget: 3 } total_rollouts: 6000'
E=asking-test
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --set "$SET"
start w1 "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
start expert "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $E "$CFG" --set "$SET"
start policy "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" \
  --out "$WORK/run" --no-progress
deadline=$(( $(date +%s) + 60 ))
until "$BIN/arl" status --domain $DOMAIN --wait 0.4 > "$WORK/status.txt" 2>&1 &&
      grep -q "learner: stopped asking since iteration [0-9]*: the query budget is spent" "$WORK/status.txt"; do
  [ "$(date +%s)" -lt "$deadline" ] || { cat "$WORK/status.txt"; fail "status never said the learner stopped asking"; }
  kill -0 "$PID_policy" 2>/dev/null || { cat "$WORK/status.txt"; fail "the run ended before status said so"; }
done
said=$(grep -o "learner: .*" "$WORK/status.txt")
echo "status: $said"
wait "$PID_policy" || fail "arl-policy failed"
Q="$WORK/run/queries-1.csv"
[ "$(( $(wc -l < "$Q") - 1 ))" -eq 3 ] || { cat "$Q"; fail "not 3 ratings"; }
last=$(awk -F, 'NR > 1 { if ($1 > m) m = $1 } END { print m + 0 }' "$Q")
echo "$said" | grep -qF "since iteration $((last + 1)):" ||
  fail "status said '$said', but the last query was in iteration $last"
echo "status_asking: passed"
