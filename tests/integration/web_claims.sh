#!/usr/bin/env bash
# Claims with a lease: two experts (arl-expert web, every experiment of the domain) and two
# experiments each waiting for a rating. The first page claims the oldest query; the second page is
# shown the other one, with the first expert's claim marked in its queue. Both experiments finish,
# every rating stored once.
# Usage: web_claims.sh BIN SRC [SHOTS_DIR]
source "$(dirname "$0")/lib.sh" "$@"
SHOTS=${3:-$WORK/shots}
rm -rf "$SHOTS"
CFG="$SRC/configs/via1_budget10.txtpb"
SET='query { budget: 3 initial_ratings: 2 scale_min: 0 scale_max: 1000 } reward_model { signal_std: 0.1 }'
for E in claims-e1 claims-e2; do
  start reward-$E "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --set "$SET"
  start worker-$E "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
done
start carol "$BIN/arl-expert" web --domain $DOMAIN --expert-id carol --listen 127.0.0.1:0
start dan "$BIN/arl-expert" web --domain $DOMAIN --expert-id dan --listen 127.0.0.1:0
wait_for "$WORK/carol.log" "http://127.0.0.1:" 30
wait_for "$WORK/dan.log" "http://127.0.0.1:" 30
C=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/carol.log")
D=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/dan.log")
for E in claims-e1 claims-e2; do
  start policy-$E "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" \
    --set 'total_rollouts: 60' --out "$WORK/$E" --no-progress
done
/usr/bin/python3 "$SRC/tests/integration/web_claims_test.py" "$C" "$D" "$SHOTS" > "$WORK/browser.log" 2>&1 ||
  { cat "$WORK/browser.log"; fail "the browser side failed (screenshots in $SHOTS)"; }
cat "$WORK/browser.log"
policies_done_once claims-e1 claims-e2
grep -q ',carol,' "$WORK/claims-e1/queries-1.csv" "$WORK/claims-e2/queries-1.csv" || fail "no rating by carol"
grep -q ',dan,' "$WORK/claims-e1/queries-1.csv" "$WORK/claims-e2/queries-1.csv" || fail "no rating by dan"
echo "web_claims: passed"
