#!/usr/bin/env bash
# A person's client (terminal and web page) suspended past its participant's lease (SIGSTOP, a
# laptop's lid closed) rejoins when it wakes: the rating the person then gives reaches the reward
# service and is stored once. Without the rejoin, Fast DDS 2.9 drops the frozen participant on
# the others' side while it keeps theirs and never exchanges the endpoints again: the rating is
# never acknowledged. Two experiments on one domain, one rated in tmux, one through the page's API.
# Usage: person_suspend.sh BIN SRC
source "$(dirname "$0")/lib.sh" "$@"
source "$(dirname "$0")/tty_lib.sh"
CFG="$SRC/configs/via1_budget10.txtpb"
SET='query { budget: 4 initial_ratings: 3 scale_min: 0 scale_max: 1000 } reward_model { signal_std: 0.1 }'
STOP_S=8  # the lease is 3 s
for E in sus-tty sus-web; do
  start "reward-$E" "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" \
    --set 'total_rollouts: 60' --store "$WORK/$E/store"
  start "worker-$E" "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
done
tty_session rate \
  "$BIN/arl-expert tty --domain $DOMAIN --experiment sus-tty --expert-id carol 2> $WORK/tty.log"
start web "$BIN/arl-expert" web --domain $DOMAIN --experiment sus-web --expert-id alice \
  --listen 127.0.0.1:0
wait_for "$WORK/web.log" "rating page for alice at http://127.0.0.1:" 30
URL=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/web.log")
for E in sus-tty sus-web; do
  start "policy-$E" "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" \
    --set 'total_rollouts: 60' --out "$WORK/$E" --store "$WORK/$E/store" --no-progress
done
state() { { curl -s -N --max-time 1 "${URL}api/events" || true; } | sed -n 's/^data: //p' | tail -1; }
# first_pending: the web client's oldest pending query id, or nothing.
first_pending() {
  state | python3 -c 'import json,sys
s=sys.stdin.read().strip()
q=json.loads(s)["queries"] if s else []
print(q[0]["query_id"] if q else "")'
}
web_rate() {
  curl -s -X POST --data-binary \
    "{\"experiment_id\":\"sus-web\",\"query_id\":$1,\"rating\":$2,\"expert_ms\":10}" "${URL}api/rate"
}
expect "== Query 1 - episode" 60
deadline=$(( $(date +%s) + 60 ))
until [ "$(first_pending)" = 1 ]; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the page never showed query 1"
done

# Both clients freeze, past their lease.
TTY_PID=$(pgrep -f "^$BIN/arl-expert tty --domain $DOMAIN --experiment sus-tty") || fail "no tty client"
kill -STOP "$TTY_PID" "$PID_web"
sleep $STOP_S
kill -CONT "$TTY_PID" "$PID_web"
sleep 0.5
send "600"; expect "Accepted: 600 stored for query 1" 30
r=$(web_rate 1 600); echo "$r" | grep -q '"ok":true' || fail "the page refused the rating: $r"
deadline=$(( $(date +%s) + 30 ))
until state | grep -q '"accepted":true'; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the page's rating of query 1 was never acknowledged"
done
grep -q "carol\] suspended for [0-9]* ms: rejoining with a new participant" "$WORK/tty.log" ||
  fail "the terminal client did not say it rejoined: $(cat "$WORK/tty.log")"
grep -q "alice\] suspended for [0-9]* ms: rejoining with a new participant" "$WORK/web.log" ||
  fail "the web client did not say it rejoined"

# Every further query: 450, in both.
deadline=$(( $(date +%s) + 180 ))
tty_rated=1
while [ ! -e "$WORK/sus-tty/summary.json" ] || [ ! -e "$WORK/sus-web/summary.json" ]; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the experiments did not finish"
  n=$(count "Accepted: ")
  if pane | sed '/^[[:space:]]*$/d' | tail -3 | grep -q "(s skip, c can't judge" && [ "$n" -eq "$tty_rated" ]; then
    send "450"; tty_rated=$((tty_rated + 1)); expect "Accepted: 450" 30
  fi
  q=$(first_pending)
  [ -z "$q" ] || web_rate "$q" 450 > /dev/null
  sleep 0.2
done
for E in sus-tty sus-web; do
  wait "$(eval echo "\$PID_policy_${E//-/_}")" || fail "arl-policy of $E failed"
  Q="$WORK/$E/queries-1.csv"
  [ "$(grep -c '^0,[0-9]*,600,' "$Q")" = 1 ] || { cat "$Q"; fail "$E: the rating after the wake-up was not used once"; }
  line=$(python3 "$SRC/tests/integration/store_check.py" "$WORK/$E/store/experiment.sqlite" "$Q") ||
    fail "$E: $line"
  echo "$E: $line"
done
echo "person_suspend: both clients rejoined after ${STOP_S} s stopped; every rating stored once"
