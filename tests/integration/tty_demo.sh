#!/usr/bin/env bash
# Demonstration on request in the terminal client, driven through tmux against real arl-reward,
# arl-policy (at most 2 demonstrations a minute per expert) and worker processes: `d` re-executes
# the episode shown and the client draws the fresh trajectory, identical to the query's; `d N`
# of an episode the experiment does not have is refused with the policy service's reason, and so
# is a third `d` within the minute. The record is unchanged by it all: `arl replay` of the store
# (in-process, no demonstrations) gives the recorded summary, and the store holds the
# experiment's episodes only.
# Usage: tty_demo.sh BIN SRC [PANES_DIR] (the captured panes are kept there).
source "$(dirname "$0")/lib.sh" "$@"
source "$(dirname "$0")/tty_lib.sh"
PANES=${3:-$WORK/panes}
rm -rf "$PANES"; mkdir -p "$PANES"
CFG="$SRC/configs/via1_budget10.txtpb"
SET='query { budget: 4 initial_ratings: 3 scale_min: 0 scale_max: 1000 } reward_model { signal_std: 0.1 }'
E=tty-demo
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" \
  --set "total_rollouts: 60" --store "$WORK/out/store"
start worker "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
start policy "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" \
  --set 'total_rollouts: 60' --out "$WORK/out" --no-progress --demonstrations-per-minute 2
tty_session rate \
  "$BIN/arl-expert tty --domain $DOMAIN --experiment $E --expert-id erin 2> $WORK/tty-stderr.log"

expect "== Query 1 - episode" 60
expect "r redraw, d demo,"
episode=$(pane | grep -o "== Query 1 - episode [0-9]*" | head -1 | grep -o '[0-9]*$')
send "d"
expect "Demonstration of episode $episode asked for"
expect "Demonstration of episode $episode arrived: re-executed on $E-w1"
pane | grep -q "Demonstration of episode $episode arrived: .* frames over 1 s (round trip [0-9]* ms); identical to the rollout of query 1" ||
  { pane; fail "the demonstration is not reported identical to query 1's rollout"; }
# The fresh trajectory is drawn: a second drawing of the via point after the report.
pane | sed -n "/Demonstration of episode $episode arrived/,\$p" | grep -q "X via point" ||
  fail "the demonstration was not drawn"
send "d 99999"
expect "Demonstration of episode 99999 refused: episode 99999 is not a finished episode of experiment 'tty-demo'"
send "d x"; expect "'d x': name an episode number"
send "d"; expect "Demonstration of episode $episode arrived" 30
until [ "$(count "Demonstration of episode $episode arrived")" -ge 2 ]; do sleep 0.1; done
send "d"
expect "Demonstration of episode $episode refused: at most 2 demonstrations per minute per expert"
rated=0
deadline=$(( $(date +%s) + 120 ))
while [ ! -e "$WORK/out/summary.json" ]; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the experiment did not finish"
  n=$(count "Accepted: ")
  if pane | tail -3 | grep -q "(s skip, c can't judge" && [ "$n" -eq "$rated" ]; then
    send "450"; rated=$((rated + 1)); expect "Accepted: 450" 30
    until [ "$(count "Accepted: ")" -ge "$rated" ]; do sleep 0.1; done
  fi
  sleep 0.1
done
pane > "$PANES/final.txt"
wait "$PID_policy" || fail "arl-policy failed"
python3 - "$WORK/out/store/experiment.sqlite" <<'PY' || fail "the store holds more than the experiment's episodes"
import sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
assert db.execute("SELECT COUNT(*) FROM rollout_results").fetchone()[0] == 60
PY
"$BIN/arl" replay "$WORK/out" > "$WORK/replay.txt" 2>&1 || { cat "$WORK/replay.txt"; fail "replay differs"; }
grep -q "summary identical to the record" "$WORK/replay.txt" || fail "replay: $(cat "$WORK/replay.txt")"
echo "tty_demo: passed ($rated ratings, 2 demonstrations, 2 refusals; panes in $PANES)"
