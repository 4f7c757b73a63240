#!/usr/bin/env bash
# Network faults. (1) 20 % of every RTPS message (data, heartbeats, acknacks, discovery) dropped
# by Fast DDS's test UDP transport in every process: the experiment completes with the result of
# the loss-free in-process run. (2) The expert cut off for 30 s (its process frozen, so its
# participant falls silent and its lease ends) while the experiment needs it, then back: it gets
# its pending query again, the experiment completes with the same result, and every rating is
# stored exactly once.
source "$(dirname "$0")/lib.sh" "$@"
CFG="$SRC/configs/via1_budget10.txtpb"
CHECK="$SRC/tests/integration/store_check.py"
CUT=${3:-30}
"$BIN/arl" experiment "$CFG" --out "$WORK/ref" --no-progress > /dev/null

ARL_TEST_DROP_PERCENT=20 "$BIN/arl" run "$CFG" --workers 2 --domain $DOMAIN --out "$WORK/loss" \
  --no-progress > "$WORK/loss.log" 2>&1 || fail "arl run under 20% loss failed"
same_summary "$WORK/ref/summary.json" "$WORK/loss/summary.json"
line=$(python3 "$CHECK" "$WORK/loss/store/experiment.sqlite" "$WORK/loss/queries-1.csv") ||
  fail "loss: $line"
echo "20% loss: summary identical, $(grep -o 'final true reward.*' "$WORK/loss.log" | head -1); $line"

"$BIN/arl" run "$CFG" --workers 2 --domain $DOMAIN --out "$WORK/cut" --no-progress \
  > "$WORK/cut.log" 2>&1 &
ARL=$!
PIDS+=("$ARL")
python3 - "$WORK/cut/store/experiment.sqlite" <<'PY' || fail "no ratings arrived"
import os, sqlite3, sys, time
deadline = time.time() + 60
while time.time() < deadline:
    try:
        db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True, timeout=1)
        if db.execute("SELECT COUNT(*) FROM ratings").fetchone()[0] >= 3:
            sys.exit(0)
    except sqlite3.Error:
        pass
    time.sleep(0.002)
sys.exit(1)
PY
ex=$(pgrep -P $ARL -x arl-expert) || fail "no expert"
kill -STOP "$ex"
before=$(python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute('SELECT COUNT(*) FROM ratings').fetchone()[0])" "$WORK/cut/store/experiment.sqlite")
sleep "$CUT"
kill -0 $ARL 2>/dev/null || fail "the run ended while the expert was cut off"
during=$(python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute('SELECT COUNT(*) FROM ratings').fetchone()[0])" "$WORK/cut/store/experiment.sqlite")
kill -CONT "$ex"
wait $ARL || fail "arl run failed after the expert came back"
same_summary "$WORK/ref/summary.json" "$WORK/cut/summary.json"
acked=$(sed -n 's/.* \([0-9]*\) ratings acknowledged as stored/\1/p' "$WORK/cut.log")
line=$(python3 "$CHECK" "$WORK/cut/store/experiment.sqlite" "$WORK/cut/queries-1.csv" "$acked") ||
  fail "cut: $line"
[ "$before" = "$during" ] || fail "ratings were stored while the expert was cut off ($before -> $during)"
# The others dropped the frozen expert's participant while it kept theirs: Fast DDS 2.9 would not
# exchange the endpoints again (one CI run hung here), so the expert rejoins with a new one.
grep -q 'rejoining with a new participant' "$WORK/cut.log" ||
  fail "the expert did not rejoin after its suspension"
echo "expert cut off ${CUT} s after $before ratings: the run waited, then finished identical; $line"
echo "network_faults: 2 passed, 0 failed"
