#!/usr/bin/env bash
# Reward transfer end to end through `arl experiment` (Fig. 11's data path): a run writes its
# expert's ratings as ratings-K.jsonl (one per query, the same as queries-K.csv), a second run
# reads them as reward_model.prior_ratings with no queries allowed, asks nothing, and learns
# more than the same run without them; a bad prior file is refused with its line named.
source "$(dirname "$0")/lib.sh" "$@"
CFG="$SRC/configs/via2_budget20.txtpb"
"$BIN/arl" experiment "$CFG" --out "$WORK/source" --no-progress > /dev/null
n=$(wc -l < "$WORK/source/ratings-1.jsonl")
q=$(( $(wc -l < "$WORK/source/queries-1.csv") - 1 ))
[ "$n" -eq "$q" ] && [ "$n" -ge 5 ] || fail "ratings-1.jsonl has $n lines for $q queries"
python3 - "$WORK/source/ratings-1.jsonl" "$WORK/source/queries-1.csv" <<'PY' || fail "ratings differ from queries"
import csv, json, sys
ratings = [json.loads(l) for l in open(sys.argv[1])]
queries = list(csv.DictReader(open(sys.argv[2])))
for r, q in zip(ratings, queries):
    assert r["episode_id"] == int(q["episode"]) and abs(r["rating"] - float(q["rating"])) < 1e-6 * max(1, abs(r["rating"])), (r, q)
    assert len(r["outcome"]) == 2
PY
"$BIN/arl" experiment "$CFG" --set 'seed: 17 query { no_queries: true }' --out "$WORK/blind" \
  --no-progress > /dev/null
"$BIN/arl" experiment "$CFG" --set "seed: 17 query { no_queries: true } reward_model { prior_ratings: \"$WORK/source/ratings-1.jsonl\" }" \
  --out "$WORK/transfer" --no-progress > /dev/null
[ "$(json_get "$WORK/transfer/summary.json" "['queries']['max']")" = 0.0 ] || fail "the transfer run asked"
[ "$(wc -l < "$WORK/transfer/ratings-17.jsonl")" -eq 0 ] || fail "the transfer run has ratings"
b=$(json_get "$WORK/blind/summary.json" "['final_reward']['mean']")
t=$(json_get "$WORK/transfer/summary.json" "['final_reward']['mean']")
python3 -c "import sys; sys.exit(0 if $t > $b + 50 else 1)" || fail "transfer $t not above blind $b"
echo '{"outcome": [1], "rating": 3}' > "$WORK/bad.jsonl"
if "$BIN/arl" experiment "$CFG" --set "reward_model { prior_ratings: \"$WORK/bad.jsonl\" }" \
  --out "$WORK/bad" --no-progress > "$WORK/bad.log" 2>&1; then fail "a bad prior file was accepted"; fi
grep -q "bad.jsonl:1: the outcome has 1 values, the task's 2" "$WORK/bad.log" ||
  { cat "$WORK/bad.log"; fail "the bad line was not named"; }
echo "transfer: 3 passed, 0 failed"
