#!/usr/bin/env bash
# A person rates a whole experiment through the web page: arl-reward, arl-policy, a worker and
# arl-expert web run as real processes; headless Chromium (web_expert_test.py) plays the
# person with the keyboard. The reward service's record (queries-1.csv, written from its
# RewardReplies) must hold exactly the typed value with the expert id, the client kind and the
# expert's time. The server refuses bad values by itself, whatever a page would send.
# Usage: web_expert.sh BIN SRC SHOTS_DIR (screenshots of every step are kept there).
source "$(dirname "$0")/lib.sh" "$@"
SHOTS=${3:-$WORK/shots}
rm -rf "$SHOTS"
CFG="$SRC/configs/via1_budget10.txtpb"
SET='query { budget: 4 initial_ratings: 3 scale_min: 0 scale_max: 1000 } reward_model { signal_std: 0.1 }'  # prior 0 +- 100: a 795 is a surprise
E=web-test
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --set "$SET"
start worker "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
start web "$BIN/arl-expert" web --domain $DOMAIN --experiment $E --expert-id alice \
  --listen 127.0.0.1:0
wait_for "$WORK/web.log" "rating page for alice at http://127.0.0.1:" 30
URL=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/web.log")
start policy "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" \
  --set 'total_rollouts: 60' --out "$WORK/out" --no-progress

# The server validates what it is sent (the query is pending by now or soon: poll for it).
post() { curl -s -o "$WORK/post.json" -w '%{http_code}' -X POST --data-binary "$1" "${URL}api/rate"; }
deadline=$(( $(date +%s) + 30 ))
until { curl -s -N --max-time 1 "${URL}api/events" || true; } | grep -q '"query_id":1'; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "no query on the event stream"
done
check_refused() {  # BODY CODE WORDS
  local code; code=$(post "$1")
  [ "$code" = "$2" ] || fail "POST $1 gave $code, expected $2: $(cat "$WORK/post.json")"
  grep -q "$3" "$WORK/post.json" || fail "POST $1: reason '$(cat "$WORK/post.json")' lacks '$3'"
}
check_refused 'not json' 400 "not JSON"
check_refused '[1,2]' 400 "not a JSON object"
check_refused '{"experiment_id":"web-test","query_id":1,"rating":"700","expert_ms":10}' 400 "finite number"
check_refused '{"experiment_id":"web-test","query_id":-1,"rating":700,"expert_ms":10}' 400 "non-negative integer"
check_refused '{"experiment_id":"web-test","query_id":1,"rating":700,"expert_ms":-5}' 400 "expert_ms"
check_refused '{"experiment_id":"web-test","query_id":99,"rating":700,"expert_ms":10}' 404 "not pending"
check_refused '{"experiment_id":"web-test","query_id":1,"rating":1e9,"expert_ms":10}' 400 "outside the scale"
check_refused '{"experiment_id":"web-test","query_id":1,"rating":700,"expert_ms":10,"prediction_visible":3}' 400 "true or false"
big=$(printf '{"experiment_id":"%05000d","query_id":1,"rating":700,"expert_ms":10}' 0)
code=$(post "$big"); [ "$code" = 413 ] || [ "$code" = 400 ] || fail "a 5 kB body gave $code"

/usr/bin/python3 "$SRC/tests/integration/web_expert_test.py" "$URL" "$SHOTS" \
  "$WORK/out/summary.json" "$WORK/typed.json" > "$WORK/browser.log" 2>&1 ||
  { cat "$WORK/browser.log"; fail "the browser side failed (screenshots in $SHOTS)"; }
cat "$WORK/browser.log"
wait "$PID_policy" || fail "arl-policy failed"

# The record: the first query's row holds exactly what was typed, by alice, through the web,
# with a measured expert's time; no rating of the refused attempts is in it.
ep=$(json_get "$WORK/typed.json" "['episode_id']")
cj=$(json_get "$WORK/typed.json" "['cant_judge_episode']")
Q="$WORK/out/queries-1.csv"
head -1 "$Q" | grep -qx 'iteration,episode,rating,sigma_ratio,expert,client,expert_seconds,prediction_visible,cant_judge' ||
  fail "queries-1.csv header: $(head -1 "$Q")"
row=$(awk -F, -v ep="$ep" 'NR > 1 && $2 == ep' "$Q")
[ -n "$row" ] || { cat "$Q"; fail "episode $ep not in queries-1.csv"; }
IFS=, read -r _ _ rating _ expert client secs visible cant <<< "$row"
[ "$rating" = 795 ] && [ "$cant" = 0 ] || fail "stored rating $rating (can't judge $cant), typed 795"
[ "$expert" = alice ] || fail "stored expert '$expert'"
[ "$client" = web ] || fail "stored client '$client'"
# The prediction was revealed by the look-again question before the final submit: recorded.
[ "$visible" = 1 ] || fail "prediction_visible $visible, but the prediction was shown"
awk -F, -v ep="$cj" 'NR > 1 && $2 == ep && $8 == 0 { ok = 1 } END { exit !ok }' "$Q" ||
  fail "the can't-judge row says the prediction was visible"
python3 -c "import sys; s=float('$secs'); sys.exit(0 if 0.5 < s < 300 else 1)" ||
  fail "expert's time $secs s is not the time the browser took"
# "Can't judge": stored as such, no rating, and never asked again.
[ "$(awk -F, -v ep="$cj" 'NR > 1 && $2 == ep' "$Q" | wc -l)" = 1 ] || { cat "$Q"; fail "episode $cj asked again"; }
awk -F, -v ep="$cj" 'NR > 1 && $2 == ep && $3 == "nan" && $9 == 1 { ok = 1 } END { exit !ok }' "$Q" ||
  { cat "$Q"; fail "episode $cj not stored as can't judge"; }
n=$(( $(wc -l < "$Q") - 1 ))
[ "$n" -ge 2 ] || fail "only $n ratings stored"
awk -F, 'NR > 1 && ($5 != "alice" || $6 != "web") { exit 1 }' "$Q" || { cat "$Q"; fail "a rating not from alice/web"; }
grep -c ',1500,' "$Q" > /dev/null && fail "the refused 1500 was stored"
# The panel's words on asking, against the record: quiet since the iteration after the last
# one with a query, if that was not the last of the run's 3 iterations.
last=$(awk -F, 'NR > 1 { if ($1 > m) m = $1 } END { print m + 0 }' "$Q")
said=$(json_get "$WORK/typed.json" "['final_progress']")
if [ "$last" -lt 2 ]; then
  echo "$said" | grep -qF "stopped asking since iteration $((last + 1)): " ||
    fail "the panel says '$said' at the end, not that the learner stopped asking after iteration $last"
else
  echo "$said" | grep -q "stopped asking" && fail "the panel says '$said', but the last iteration asked"
fi
ls "$SHOTS"/*.png > /dev/null || fail "no screenshots"
echo "web_expert: passed ($n ratings stored, screenshots in $SHOTS)"
