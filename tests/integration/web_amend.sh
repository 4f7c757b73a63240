#!/usr/bin/env bash
# Amend and undo end to end: `arl run --expert web` (arl-reward, arl-policy, a worker and the
# page, on an experiment store), headless Chromium (web_amend_test.py) amends one rating with
# the keyboard and undoes another. The store keeps every version, each correction naming the
# rating it replaces; `arl replay` of the store, which applies the corrections where the
# reward service did, gives the recorded result, and a store whose amendment is altered does not.
# The page's server refuses an amendment of a rating that is not the expert's.
# Usage: web_amend.sh BIN SRC SHOTS_DIR (screenshots of every step are kept there).
source "$(dirname "$0")/lib.sh" "$@"
SHOTS=${3:-$WORK/shots}
rm -rf "$SHOTS"
CFG="$SRC/configs/via1_budget10.txtpb"
SET='query { budget: 4 initial_ratings: 3 scale_min: 0 scale_max: 1000 } reward_model { signal_std: 0.1 }'
start run "$BIN/arl" run "$CFG" --set "$SET" --set 'total_rollouts: 60' --expert web \
  --listen 127.0.0.1:0 --expert-id erin --domain $DOMAIN --experiment web-amend --out "$WORK/run"
wait_for "$WORK/run.log" "rating page for erin at http://127.0.0.1:" 30
URL=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/run.log")

# Nothing of erin's to amend or undo yet: the page's server says so, and sends nothing.
post() { curl -s -o "$WORK/post.json" -w '%{http_code}' -X POST --data-binary "$2" "${URL}api/$1"; }
code=$(post amend '{"experiment_id":"web-amend","query_id":1,"rating":100}')
[ "$code" = 404 ] && grep -q "no accepted rating of yours" "$WORK/post.json" ||
  fail "amend before any rating: $code $(cat "$WORK/post.json")"
code=$(post amend '{"experiment_id":"web-amend","query_id":1,"rating":"x"}')
[ "$code" = 400 ] && grep -q "finite number" "$WORK/post.json" || fail "amend with a string: $code"
code=$(post undo '{}')
[ "$code" = 409 ] && grep -q "nothing to undo" "$WORK/post.json" || fail "undo of nothing: $code"

/usr/bin/python3 "$SRC/tests/integration/web_amend_test.py" "$URL" "$SHOTS" \
  "$WORK/run/summary.json" "$WORK/did.json" > "$WORK/browser.log" 2>&1 ||
  { cat "$WORK/browser.log"; fail "the browser side failed (screenshots in $SHOTS)"; }
cat "$WORK/browser.log"
wait "$PID_run" || fail "arl run failed"

# The record: both versions of each corrected rating, linked.
STORE="$WORK/run/store/experiment.sqlite"
python3 - "$STORE" "$WORK/did.json" <<'PY' || fail "the store does not keep the corrections"
import json, sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
did = json.load(open(sys.argv[2]))
rows = {r[0]: r for r in db.execute(
    "SELECT rating_id, query_id, rating, kind, amends_rating_id, applies_from_iteration, expert_id "
    "FROM ratings ORDER BY rating_id")}
def chain(q):
    return [r for r in rows.values() if r[1] == q]
a = chain(did["amended_query"])
assert [(r[2], r[3]) for r in a] == [(700.0, "rating"), (200.0, "amendment")], a
assert a[1][4] == a[0][0] and a[1][5] >= 1 and a[1][6] == "erin", a
u = chain(did["undone_query"])
assert [(r[2], r[3]) for r in u] == [(500.0, "rating"), (0.0, "undo")], u
assert u[1][4] == u[0][0], u
print("store: query %d 700 -> 200 (amends rating %d, from iteration %d); query %d 500 -> undo"
      % (did["amended_query"], a[0][0], a[1][5], did["undone_query"]))
PY

# Deterministic: the in-process replay applies the corrections where the service did.
"$BIN/arl" replay "$WORK/run" > "$WORK/replay.txt" || { cat "$WORK/replay.txt"; fail "replay differs"; }
cat "$WORK/replay.txt"
grep -q "2 amendment(s) applied; summary identical to the record" "$WORK/replay.txt" ||
  fail "replay: $(cat "$WORK/replay.txt")"
# The export gives each rating's standing value: 200 (first 700), and none for the undone one.
"$BIN/arl" export "$WORK/run" --ratings "$WORK/ratings.jsonl" 2> "$WORK/export.log" || fail "export"
python3 - "$WORK/ratings.jsonl" "$WORK/did.json" <<'PY' || fail "the export does not give the standing values"
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
did = json.load(open(sys.argv[2]))
by = {l["query_id"]: l for l in lines}
a = by[did["amended_query"]]
assert a["rating"] == 200.0 and a["first_rating"] == 700.0, a
assert did["undone_query"] not in by, by.keys()
print("export: %d ratings, query %d exported as 200 (first 700), the undone one left out"
      % (len(lines), did["amended_query"]))
PY
grep -q "2 corrected: their standing value" "$WORK/export.log" || fail "export: $(cat "$WORK/export.log")"
# The amendment counted: with another amended value the replay is not the record.
python3 -c "import sqlite3,sys; db=sqlite3.connect(sys.argv[1]); db.execute(\"UPDATE ratings SET rating = 900 WHERE kind = 'amendment'\"); db.commit()" "$STORE"
if "$BIN/arl" replay "$WORK/run" > "$WORK/replay2.txt"; then
  fail "the replay with another amended value matched the record: $(cat "$WORK/replay2.txt")"
fi
grep -q "DIFFERENT" "$WORK/replay2.txt" || fail "replay of the altered store: $(cat "$WORK/replay2.txt")"
ls "$SHOTS"/*.png > /dev/null || fail "no screenshots"
echo "web_amend: passed (screenshots in $SHOTS)"
