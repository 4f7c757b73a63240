#!/usr/bin/env bash
# `arl export DIR --ratings out.jsonl` writes every stored rating with its outcome, one JSON
# object per line; `arl replay DIR` recomputes the experiment in-process from the store and
# finds it identical to the record, and finds a store whose rating was altered different.
source "$(dirname "$0")/lib.sh" "$@"
CFG="$SRC/configs/via2_budget20.txtpb"
"$BIN/arl" run "$CFG" --workers 2 --domain $DOMAIN --out "$WORK/run" --no-progress \
  > "$WORK/run.log" 2>&1 || fail "arl run failed"
"$BIN/arl" replay "$WORK/run" > "$WORK/replay.txt" || { cat "$WORK/replay.txt"; fail "replay"; }
grep -q "summary identical to the record" "$WORK/replay.txt" || fail "replay: $(cat "$WORK/replay.txt")"
echo "$(cat "$WORK/replay.txt")"
"$BIN/arl" export "$WORK/run" --ratings "$WORK/ratings.jsonl" 2> "$WORK/export.log" ||
  fail "export: $(cat "$WORK/export.log")"
python3 - "$WORK/ratings.jsonl" "$WORK/run/store/experiment.sqlite" "$WORK/run/queries-1.csv" <<'PY' ||
import csv, json, sqlite3, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
db = sqlite3.connect(f"file:{sys.argv[2]}?mode=ro", uri=True)
stored = db.execute("SELECT r.query_id, q.episode_id, r.rating, r.expert_id FROM ratings r "
                    "JOIN queries q USING (query_id) ORDER BY r.rating_id").fetchall()
used = [(int(r["episode"]), float(r["rating"])) for r in csv.DictReader(open(sys.argv[3]))]
assert len(lines) == len(stored) == len(used) > 0, (len(lines), len(stored), len(used))
for l, (q, e, v, x) in zip(lines, stored):
    for key in ("outcome", "rating", "episode_id", "query_id", "expert_id", "iteration",
                "unix_time_ns"):
        assert key in l, key
    assert (l["query_id"], l["episode_id"], l["rating"], l["expert_id"]) == (q, e, v, x), l
    assert len(l["outcome"]) == 2 and all(isinstance(o, float) for o in l["outcome"]), l
exported = sorted((l["episode_id"], l["rating"]) for l in lines)
for (e1, v1), (e2, v2) in zip(exported, sorted(used)):  # the CSV has 10 significant digits
    assert e1 == e2 and abs(v1 - v2) < 1e-6 * max(1, abs(v2)), (e1, v1, e2, v2)
print(f"export: {len(lines)} lines, each matching the store and the queries CSV")
PY
  fail "the export does not match the store"
# Alter one stored rating: the replay must notice.
python3 -c "import sqlite3,sys; db=sqlite3.connect(sys.argv[1]); db.execute('UPDATE ratings SET rating = rating + 50 WHERE rating_id = 3'); db.commit()" \
  "$WORK/run/store/experiment.sqlite"
if "$BIN/arl" replay "$WORK/run" > "$WORK/replay2.txt"; then
  fail "the replay of an altered store passed: $(cat "$WORK/replay2.txt")"
fi
grep -q "DIFFERENT" "$WORK/replay2.txt" || fail "replay of the altered store: $(cat "$WORK/replay2.txt")"
echo "export_replay: 3 passed, 0 failed"
