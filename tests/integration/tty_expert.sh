#!/usr/bin/env bash
# A person rates a whole experiment in the terminal client, driven through tmux (send-keys,
# capture-pane) against real arl-reward, arl-policy and worker processes: a bad number is
# re-prompted with the reason, skip keeps the query in the queue, a good number is accepted and
# stored with the expert id, the client kind and the expert's time; a rating is amended (`a N`),
# listed with its versions (`h`) and undone (`u`).
# Usage: tty_expert.sh BIN SRC [PANES_DIR] (the captured panes are kept there).
source "$(dirname "$0")/lib.sh" "$@"
source "$(dirname "$0")/tty_lib.sh"
PANES=${3:-$WORK/panes}
rm -rf "$PANES"; mkdir -p "$PANES"
CFG="$SRC/configs/via1_budget10.txtpb"
SET='query { budget: 4 initial_ratings: 3 scale_min: 0 scale_max: 1000 } reward_model { signal_std: 0.1 }'  # prior 0 +- 100: a 795 is a surprise
E=tty-test
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --set "$SET"
start worker "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
start policy "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" \
  --set 'total_rollouts: 60' --out "$WORK/out" --no-progress
tty_session rate \
  "$BIN/arl-expert tty --domain $DOMAIN --experiment $E --expert-id carol 2> $WORK/tty-stderr.log"

expect "== Query 1 - episode" 60
expect "Rating 0 .. 1000 (s skip, c can't judge"
expect "X via point"
send "abc"; expect "'abc' is not a number."
send "12x"; expect "'12x' is not a number."
send "1500"; expect "1500 is outside the scale."
sleep 1  # the expert's time counts from the first showing, across the skip: > 1.5 s
send "s"; expect "Skipped query 1; it stays in the queue."
# The only query: it comes back.
[ "$(count '== Query 1 - episode')" -ge 2 ] || expect "== Query 1 - episode" 5
until [ "$(count '== Query 1 - episode')" -ge 2 ]; do sleep 0.1; done
sleep 0.5
send "600"; expect "Accepted: 600 stored for query 1"
pane | grep -q "Accepted: 600 stored for query 1 (round trip [0-9]* ms)" || fail "no round trip shown"
# Amend the rating just given (a VALUE), see it in the history (h), then undo it (u): each
# answered by the reward service with the rating's new version.
send "a 1500"; expect "1500 is outside the scale 0 .. 1000."
send "a 650"; expect "Amended: query 1 is now 650 (version 2); the model uses it from its next iteration"
send "h"; expect "600 -> 650  (amended)"
send "u"; expect "Undone: your rating of query 1 is withdrawn (version 3)"
send "u"; expect "Not undone: nothing to undo: no rating of yours stands."
send "a 700"; expect "Nothing to amend: no rating of yours stands."
send "h"; expect "600 -> 650 -> withdrawn  (amended)"
expect "== Query 2 - episode"
send "c"; expect "Can't judge: recorded for query 2"
cj=$(pane | grep -o "Can't judge: recorded for query 2; episode [0-9]*" | grep -o '[0-9]*$')
rated=2
# Every further query: 450.
deadline=$(( $(date +%s) + 120 ))
while [ ! -e "$WORK/out/summary.json" ]; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the experiment did not finish"
  n=$(( $(count "Accepted: ") + $(count "Can't judge: recorded") ))
  if pane | tail -3 | grep -q "(s skip, c can't judge" && [ "$n" -eq "$rated" ]; then
    send "450"; rated=$((rated + 1)); expect "Accepted: 450" 30
  fi
  sleep 0.1
done
pane > "$PANES/final.txt"
wait "$PID_policy" || fail "arl-policy failed"
Q="$WORK/out/queries-1.csv"
cat "$Q"
row=$(awk -F, 'NR == 2' "$Q")
IFS=, read -r _ _ rating _ expert client secs _ <<< "$row"
[ "$rating" = 600 ] || fail "stored $rating, typed 600"
[ "$expert" = carol ] && [ "$client" = tty ] || fail "stored as '$expert' via '$client'"
python3 -c "import sys; s=float('$secs'); sys.exit(0 if 1.5 < s < 120 else 1)" || fail "expert's time $secs"
grep -q ',1500,' "$Q" && fail "a refused value was stored"
grep -q "^0,$cj,nan,.*,carol,tty,.*,1\$" "$Q" || fail "episode $cj not stored as can't judge"
[ "$(grep -c "^[0-9]*,$cj," "$Q")" = 1 ] || fail "episode $cj asked again"
n=$(( $(wc -l < "$Q") - 1 ))
[ "$n" = "$rated" ] || fail "$n ratings stored, $rated typed"
echo "tty_expert: passed ($n ratings, panes in $PANES)"
