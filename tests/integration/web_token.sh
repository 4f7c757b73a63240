#!/usr/bin/env bash
# The page is not an open door: bound off loopback arl-expert web refuses to start without a
# token; with --token-file every request without the token, or with a wrong one, gets 401 and
# changes nothing; the page opened with ?token= works as usual (headless Chromium rates the
# whole experiment through it).
# Usage: web_token.sh BIN SRC [SHOTS_DIR]
source "$(dirname "$0")/lib.sh" "$@"
SHOTS=${3:-$WORK/shots}
rm -rf "$SHOTS"
# Not loopback, no token: refused before anything listens.
if "$BIN/arl-expert" web --domain $DOMAIN --listen 0.0.0.0:0 > "$WORK/open.log" 2>&1; then
  fail "arl-expert web listened on 0.0.0.0 without a token"
fi
grep -q "reachable from other machines: give --token-file" "$WORK/open.log" || { cat "$WORK/open.log"; fail "no reason"; }
echo short > "$WORK/short.token"
if "$BIN/arl-expert" web --domain $DOMAIN --listen 127.0.0.1:0 --token-file "$WORK/short.token" > "$WORK/short.log" 2>&1; then
  fail "a 5-character token was accepted"
fi
grep -q "at least 16 characters" "$WORK/short.log" || { cat "$WORK/short.log"; fail "no reason for the short token"; }

TOKEN=$(od -An -N16 -tx1 /dev/urandom | tr -d ' \n')
echo "$TOKEN" > "$WORK/page.token"
CFG="$SRC/configs/via1_budget10.txtpb"
SET='query { budget: 4 initial_ratings: 3 scale_min: 0 scale_max: 1000 } reward_model { signal_std: 0.1 }'  # prior 0 +- 100: a 795 is a surprise
E=token-test
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --set "$SET"
start worker "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
start web "$BIN/arl-expert" web --domain $DOMAIN --experiment $E --expert-id alice \
  --listen 127.0.0.1:0 --token-file "$WORK/page.token"
wait_for "$WORK/web.log" "rating page for alice at http://127.0.0.1:" 30
grep -q "$TOKEN" "$WORK/web.log" && fail "the token was printed to the log"
URL=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/web.log")
start policy "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" \
  --set 'total_rollouts: 60' --out "$WORK/out" --no-progress
deadline=$(( $(date +%s) + 30 ))
until { curl -s -N --max-time 1 -H "Authorization: Bearer $TOKEN" "${URL}api/events" || true; } | grep -q '"query_id":1'; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "no query on the event stream (with the token)"
done
code() { curl -s -o "$WORK/body" -w '%{http_code}' "$@"; }
RATE='{"experiment_id":"token-test","query_id":1,"rating":700,"expert_ms":10}'
for args in "" "-H Authorization:Bearer_$TOKEN" "-H Authorization:Bearer\ ${TOKEN}x" \
            "-H Cookie:arl_token=${TOKEN:0:31}" ; do
  c=$(eval code -X POST --data-binary "'$RATE'" $args "${URL}api/rate")
  [ "$c" = 401 ] || fail "POST /api/rate with '$args' gave $c: $(cat "$WORK/body")"
done
c=$(code -X POST --data-binary "$RATE" "${URL}api/rate?token=wrong$TOKEN"); [ "$c" = 401 ] || fail "?token=wrong gave $c"
for path in "" "app.js" "api/events"; do
  c=$(code --max-time 2 "${URL}$path"); [ "$c" = 401 ] || fail "GET /$path without the token gave $c"
done
grep -q "wrong access token" "$WORK/body" || grep -q "needs its access token" "$WORK/body" || fail "401 without a reason"
# Nothing changed: query 1 is still pending, and no rating of 700 reached the reward service.
{ curl -s -N --max-time 1 -H "Authorization: Bearer $TOKEN" "${URL}api/events" || true; } | grep -q '"query_id":1' ||
  fail "query 1 is no longer pending after refused requests"

/usr/bin/python3 "$SRC/tests/integration/web_expert_test.py" "${URL}?token=$TOKEN" "$SHOTS" \
  "$WORK/out/summary.json" "$WORK/typed.json" > "$WORK/browser.log" 2>&1 ||
  { cat "$WORK/browser.log"; fail "the page opened with its token did not work"; }
wait "$PID_policy" || fail "arl-policy failed"
Q="$WORK/out/queries-1.csv"
grep -q ',700,' "$Q" && { cat "$Q"; fail "a refused request's rating was stored"; }
grep -q '^0,[0-9]*,795,' "$Q" || { cat "$Q"; fail "the browser's rating was not stored"; }
echo "web_token: passed"
