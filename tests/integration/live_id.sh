#!/usr/bin/env bash
# An experiment id that is live on the domain is refused at start, in one sentence naming the
# participant that holds it and since when (issue 21, item 5): a second `arl run`, a lone
# `arl-policy` and a lone `arl-reward` with the id of a running experiment each exit 3 at once,
# print no rejection lines, and leave the running experiment to finish as if alone. Once it has
# finished, the same id starts again.
source "$(dirname "$0")/lib.sh" "$@"
CFG="$SRC/configs/via1_budget10.txtpb"
SET='task { via_point { time_step: 0.0005 } }'
E=live-id
"$BIN/arl" experiment "$CFG" --set "$SET" --out "$WORK/ref" --no-progress > /dev/null
# No expert yet: the first run waits at its first query while the others try to start.
start first "$BIN/arl" run "$CFG" --set "$SET" --domain $DOMAIN --experiment $E --workers 2 \
  --expert none --out "$WORK/first" --no-progress
deadline=$(( $(date +%s) + 60 ))
until python3 - "$WORK/first/store/experiment.sqlite" 2> /dev/null <<'PY'
import sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
sys.exit(0 if db.execute("SELECT COUNT(*) FROM rollout_results").fetchone()[0] > 0 else 1)
PY
do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the first run stored no rollout within 60 s"
  sleep 0.1
done
reward_pid=$(pgrep -f -- "arl-reward .*--experiment $E( |$)") || fail "no arl-reward of $E"
policy_pid=$(pgrep -f -- "arl-policy .*--experiment $E( |$)") || fail "no arl-policy of $E"

# refused NAME WHO PID CMD...: CMD exits 3 (within 30 s: a loaded CI machine) with the one sentence
# naming WHO (pid PID).
refused() {
  local name=$1 who=$2 pid=$3; shift 3
  local t0=$(date +%s) code=0
  timeout 30 "$@" > "$WORK/$name.log" 2>&1 || code=$?
  [ "$code" = 3 ] || fail "$name: exit $code, expected 3 (refused): $(cat "$WORK/$name.log")"
  grep -q "experiment '$E' is already running on this DDS domain: its .* service is $who (pid $pid on .*), since 20[0-9-]* [0-9:]* UTC; stop it first, or give another --experiment" "$WORK/$name.log" ||
    fail "$name: not the sentence naming $who (pid $pid): $(cat "$WORK/$name.log")"
  [ "$(grep -c 'already running' "$WORK/$name.log")" = 1 ] ||
    fail "$name: the sentence came more than once: $(cat "$WORK/$name.log")"
  ! grep -q "refused (\|another participant\|held by" "$WORK/$name.log" ||
    fail "$name: rejection lines: $(cat "$WORK/$name.log")"
  echo "$name refused in $(( $(date +%s) - t0 )) s: $(grep 'already running' "$WORK/$name.log")"
}
refused second-run "arl-policy/$E" "$policy_pid" \
  "$BIN/arl" run "$CFG" --set "$SET" --domain $DOMAIN --experiment $E --workers 1 \
  --out "$WORK/second" --no-progress
[ -z "$(pgrep -f -- "--out $WORK/second")" ] || fail "the refused run left processes"
refused lone-policy "arl-policy/$E" "$policy_pid" \
  "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" --out "$WORK/lone" --no-progress
[ ! -e "$WORK/lone/store" ] || fail "the refused arl-policy made a store"
refused lone-reward "arl-reward/$E" "$reward_pid" \
  "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" --store "$WORK/lone-reward"
[ ! -e "$WORK/lone-reward/experiment.sqlite" ] || fail "the refused arl-reward made a store"

kill -0 "$PID_first" || fail "the first run ended while waiting for its expert"
start expert "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $E "$CFG" --set "$SET"
wait "$PID_first" || fail "the first run failed after the refused starts"
same_summary "$WORK/ref/summary.json" "$WORK/first/summary.json"
cmp -s "$WORK/ref/queries-1.csv" "$WORK/first/queries-1.csv" || fail "the first run's queries differ"
# Its holders have gone: the id is free again.
"$BIN/arl" run "$CFG" --domain $DOMAIN --experiment $E --workers 1 --set 'total_rollouts: 40' \
  --out "$WORK/again" --no-progress > "$WORK/again.log" 2>&1 || fail "the id was not free after the run"
echo "live_id: 3 refused, the running experiment finished identical, the id free afterwards"
