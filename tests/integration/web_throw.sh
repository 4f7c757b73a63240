#!/usr/bin/env bash
# The rating page draws the throwing task from its generic scene alone: a throw experiment over
# DDS (arl-reward, arl-policy, an ODE worker running the arm) asks its first query of arl-expert
# web, and headless Chromium (web_throw_test.py) checks the drawing of the arm, the ball's flight,
# the basket and the ground against the query's frames, then rates it; the reward service stores
# the rating under the expert's id.
# Usage: web_throw.sh BIN SRC [SHOTS_DIR] (screenshots of every step are kept there).
source "$(dirname "$0")/lib.sh" "$@"
SHOTS=${3:-$WORK/shots}
rm -rf "$SHOTS"
CFG="$SRC/configs/throw_pi.txtpb"
SET='total_rollouts: 20 query { budget: 1 initial_ratings: 1 }'
E=web-throw
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --set "$SET"
start worker "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
start web "$BIN/arl-expert" web --domain $DOMAIN --experiment $E --expert-id tara --listen 127.0.0.1:0
wait_for "$WORK/web.log" "rating page for tara at http://127.0.0.1:" 30
URL=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/web.log")
start policy "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" \
  --out "$WORK/out" --no-progress
/usr/bin/python3 "$SRC/tests/integration/web_throw_test.py" "$URL" "$SHOTS" > "$WORK/browser.log" 2>&1 ||
  { cat "$WORK/browser.log"; fail "the browser side failed (screenshots in $SHOTS)"; }
cat "$WORK/browser.log"
wait "$PID_policy" || fail "arl-policy failed"
awk -F, 'NR == 2 && $3 == 500 && $5 == "tara" && $6 == "web" { ok = 1 } END { exit !ok }' \
  "$WORK/out/queries-1.csv" || { cat "$WORK/out/queries-1.csv"; fail "the rating of 500 is not stored"; }
echo "web_throw: passed (screenshots in $SHOTS)"
