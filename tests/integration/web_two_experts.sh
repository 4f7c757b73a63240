#!/usr/bin/env bash
# Two experts (two arl-expert web processes, a browser each) on one experiment: both are shown
# the pending query, a reloaded page gets it back, the first rating is the one stored (exactly
# once), and the other page says who rated it.
# Usage: web_two_experts.sh BIN SRC [SHOTS_DIR]
source "$(dirname "$0")/lib.sh" "$@"
SHOTS=${3:-$WORK/shots}
rm -rf "$SHOTS"
CFG="$SRC/configs/via1_budget10.txtpb"
SET='query { budget: 3 initial_ratings: 2 scale_min: 0 scale_max: 1000 } reward_model { signal_std: 0.1 }'  # prior 0 +- 100: a 795 is a surprise
E=two-experts
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --set "$SET"
start worker "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
start alice "$BIN/arl-expert" web --domain $DOMAIN --experiment $E --expert-id alice --listen 127.0.0.1:0
start bob "$BIN/arl-expert" web --domain $DOMAIN --experiment $E --expert-id bob --listen 127.0.0.1:0
wait_for "$WORK/alice.log" "http://127.0.0.1:" 30
wait_for "$WORK/bob.log" "http://127.0.0.1:" 30
A=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/alice.log")
B=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/bob.log")
start policy "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" \
  --set 'total_rollouts: 60' --out "$WORK/out" --no-progress
/usr/bin/python3 "$SRC/tests/integration/web_two_experts_test.py" "$A" "$B" "$SHOTS" \
  "$WORK/out/summary.json" "$WORK/typed.json" > "$WORK/browser.log" 2>&1 ||
  { cat "$WORK/browser.log"; fail "the browser side failed (screenshots in $SHOTS)"; }
wait "$PID_policy" || fail "arl-policy failed"
Q="$WORK/out/queries-1.csv"
ep=$(json_get "$WORK/typed.json" "['episode_id']")
[ "$(awk -F, -v ep="$ep" 'NR > 1 && $2 == ep' "$Q" | wc -l)" = 1 ] || { cat "$Q"; fail "episode $ep stored more than once"; }
awk -F, -v ep="$ep" 'NR > 1 && $2 == ep && $3 == 640 && $5 == "alice" { ok = 1 } END { exit !ok }' "$Q" ||
  { cat "$Q"; fail "episode $ep is not Alice's 640"; }
grep -q ',bob,' "$Q" && { cat "$Q"; fail "a rating by bob was stored"; }
echo "web_two_experts: passed"
