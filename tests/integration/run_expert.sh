#!/usr/bin/env bash
# `arl run --expert ...`: web starts the rating page, prints its URL and waits for the person
# (headless Chromium rates every query); none starts no expert, and an arl-expert started apart
# joins the run and gives the in-process result; a wrong --expert is refused before anything
# starts.
# Usage: run_expert.sh BIN SRC [SHOTS_DIR]
source "$(dirname "$0")/lib.sh" "$@"
SHOTS=${3:-$WORK/shots}
rm -rf "$SHOTS"
CFG="$SRC/configs/via1_budget10.txtpb"
SET='query { budget: 4 initial_ratings: 3 scale_min: 0 scale_max: 1000 } reward_model { signal_std: 0.1 }'  # prior 0 +- 100: a 795 is a surprise

# A wrong --expert: a clear error, exit 2, no output directory.
if "$BIN/arl" run "$CFG" --expert robot --domain $DOMAIN --out "$WORK/bad" > "$WORK/bad.log" 2>&1; then
  fail "--expert robot was accepted"
fi
grep -q "expert 'robot': use web, tty, programmed or none" "$WORK/bad.log" || { cat "$WORK/bad.log"; fail "no reason given"; }
[ ! -e "$WORK/bad" ] || fail "--expert robot left an output directory"

# --expert web: the URL is printed, the run waits for the person, who rates every query.
start run "$BIN/arl" run "$CFG" --set "$SET" --set 'total_rollouts: 60' --expert web \
  --listen 127.0.0.1:0 --expert-id dana --domain $DOMAIN --experiment run-web --out "$WORK/web"
wait_for "$WORK/run.log" "rating page for dana at http://127.0.0.1:" 30
grep -q "waits for your ratings on the page" "$WORK/run.log" || fail "arl run did not say it waits"
URL=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/run.log")
sleep 3
[ ! -e "$WORK/web/summary.json" ] || fail "the run finished without the person"
/usr/bin/python3 "$SRC/tests/integration/web_expert_test.py" "$URL" "$SHOTS" \
  "$WORK/web/summary.json" "$WORK/typed.json" > "$WORK/browser.log" 2>&1 ||
  { cat "$WORK/browser.log"; fail "the browser side failed"; }
wait "$PID_run" || fail "arl run --expert web failed"
awk -F, 'NR > 1 && ($5 != "dana" || $6 != "web") { exit 1 }' "$WORK/web/queries-1.csv" ||
  { cat "$WORK/web/queries-1.csv"; fail "ratings not stored as dana's from the web"; }
grep -q "^0,[0-9]*,795,.*,dana,web," "$WORK/web/queries-1.csv" || fail "795 not stored"
grep -q "^0,[0-9]*,nan,.*,dana,web,.*,1$" "$WORK/web/queries-1.csv" || fail "can't judge not stored"

# --expert none: nothing rates until an expert joins from elsewhere; the result is then the
# in-process one.
"$BIN/arl" experiment "$CFG" --set "$SET" --set 'total_rollouts: 60' --out "$WORK/inproc" \
  --no-progress > /dev/null
start none "$BIN/arl" run "$CFG" --set "$SET" --set 'total_rollouts: 60' --expert none \
  --domain $DOMAIN --experiment run-none --out "$WORK/none" --no-progress
wait_for "$WORK/none.log" "waits for an expert on DDS domain $DOMAIN" 30
sleep 3
[ ! -e "$WORK/none/summary.json" ] || fail "the run finished with no expert"
start joined "$BIN/arl-expert" programmed --expert-id programmed --domain $DOMAIN \
  --experiment run-none "$CFG" --set "$SET"
wait "$PID_none" || fail "arl run --expert none failed"
same_summary "$WORK/inproc/summary.json" "$WORK/none/summary.json"
cmp "$WORK/inproc/queries-1.csv" "$WORK/none/queries-1.csv" || fail "queries differ"
echo "run_expert: passed"
