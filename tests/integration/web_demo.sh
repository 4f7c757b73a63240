#!/usr/bin/env bash
# Demonstration on request through the rating page (Table I: "demonstrate the corresponding
# trajectory"): real arl-reward, arl-policy (at most 2 demonstrations a minute per expert), a
# worker and `arl-expert web`, with headless Chromium (web_demo_test.py) pressing `d`. The
# fresh trajectory played equals the episode's original rollout bit for bit (a simulated worker
# is deterministic), a request over the limit is refused with the reason, the demonstrations are
# not stored as episodes, and the run's summary.json equals that of a run of the same seed
# without demonstrations. The page's server refuses a demonstration of a query it does not know.
# Usage: web_demo.sh BIN SRC SHOTS_DIR (screenshots of every step are kept there).
source "$(dirname "$0")/lib.sh" "$@"
SHOTS=${3:-$WORK/shots}
rm -rf "$SHOTS"
CFG="$SRC/configs/via1_budget10.txtpb"
SET='query { budget: 4 initial_ratings: 3 scale_min: 0 scale_max: 1000 } reward_model { signal_std: 0.1 }'

# run NAME [--no-demo]: the system on its own domain and experiment, rated by the browser.
run() {
  local name=$1; shift
  local e=web-demo-$name dom=$((DOMAIN + ${#name}))
  start "${name}_reward" "$BIN/arl-reward" --domain $dom --experiment $e "$CFG" --set "$SET"
  start "${name}_worker" "$BIN/arl-sim-worker" --domain $dom --worker-id $name-w1 --experiment $e
  start "${name}_policy" "$BIN/arl-policy" --domain $dom --experiment $e "$CFG" --set "$SET" \
    --set 'total_rollouts: 60' --out "$WORK/$name" --no-progress --demonstrations-per-minute 2
  start "${name}_web" "$BIN/arl-expert" web --domain $dom --experiment $e --expert-id dana \
    --listen 127.0.0.1:0
  wait_for "$WORK/${name}_web.log" "rating page for dana at http://127.0.0.1:" 30
  URL=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/${name}_web.log")
  if [ "$name" = demo ]; then
    # The server checks what the browser asks: a query it does not know, a malformed body.
    post() { curl -s -o "$WORK/post.json" -w '%{http_code}' -X POST --data-binary "$1" "${URL}api/demonstrate"; }
    code=$(post '{"experiment_id":"'$e'","query_id":4242}')
    [ "$code" = 404 ] && grep -q "neither pending nor yours" "$WORK/post.json" ||
      fail "demonstration of an unknown query: $code $(cat "$WORK/post.json")"
    code=$(post '{"experiment_id":"'$e'","query_id":-1}')
    [ "$code" = 400 ] || fail "demonstration of query -1: $code"
    code=$(post '{"experiment_id":"nope","episode_id":3}')
    [ "$code" = 404 ] && grep -q "not running on this domain" "$WORK/post.json" ||
      fail "demonstration in an unknown experiment: $code $(cat "$WORK/post.json")"
  fi
  /usr/bin/python3 "$SRC/tests/integration/web_demo_test.py" "$URL" "$SHOTS/$name" \
    "$WORK/$name/summary.json" "$WORK/$name-seen.json" "$@" > "$WORK/${name}_browser.log" 2>&1 ||
    { cat "$WORK/${name}_browser.log"; fail "the browser side of '$name' failed (screenshots in $SHOTS)"; }
  cat "$WORK/${name}_browser.log"
  local pid="PID_${name}_policy"
  wait "${!pid}" || fail "arl-policy of '$name' failed"
}

run demo
run plain --no-demo
# The experiment's numbers are the same with and without demonstrations.
same_summary "$WORK/demo/summary.json" "$WORK/plain/summary.json"
cmp -s "$WORK/demo/seed-1.csv" "$WORK/plain/seed-1.csv" || fail "seed-1.csv differs"
# Not stored: the store holds exactly the experiment's episodes and results.
for name in demo plain; do
  python3 - "$WORK/$name/store/experiment.sqlite" <<'PY' || fail "the $name store holds more than the experiment's episodes"
import sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
n = db.execute("SELECT COUNT(*) FROM rollout_results").fetchone()[0]
assert n == 60, n
PY
done
grep -q "result_not_assigned\|result_duplicate" "$WORK/demo_policy.log" &&
  fail "the policy service rejected a demonstration's result: $(grep rejected "$WORK/demo_policy.log")"
echo "web_demo: passed (summary identical with and without demonstrations; screenshots in $SHOTS)"
