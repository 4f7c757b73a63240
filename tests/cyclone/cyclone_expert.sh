#!/usr/bin/env bash
# Any DDS client can rate: a whole via-point experiment (`arl run --expert none`) rated by an
# expert written in C on Cyclone DDS. It learns that each query it answered is closed (the
# query's closing sample: Cyclone cannot decode Fast DDS's key-only dispose), its ratings are
# stored with its id and client name, and the result equals the in-process run with a
# noise-free programmed expert (the C client rates 1000 - 100 * distance exactly).
# Usage: cyclone_expert.sh BIN SRC
source "$(dirname "$0")/../integration/lib.sh" "$@"
CFG="$SRC/configs/via1_budget10.txtpb"
SET='expert { noise_std: 0 }'
"$BIN/arl" experiment "$CFG" --set "$SET" --out "$WORK/inproc" --no-progress > /dev/null || fail "in-process"
# Cyclone on loopback only, with multicast discovery there as Fast DDS's loopback participants use.
export CYCLONEDDS_URI='<CycloneDDS><Domain><General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces><AllowMulticast>true</AllowMulticast></General></Domain></CycloneDDS>'
E=cyclone-test
start cyclone "$BIN/cyclone_expert" "$DOMAIN" "$E" 150
start run "$BIN/arl" run "$CFG" --set "$SET" --expert none --domain "$DOMAIN" --experiment "$E" \
  --out "$WORK/run" --no-progress
wait "$PID_run" || fail "arl run failed"
sleep 1  # the last query's closing sample reaches the client
kill -TERM "$PID_cyclone"
wait "$PID_cyclone"; rc=$?
counts=$(grep "^cyclone_expert:" "$WORK/cyclone.log") || fail "the Cyclone client printed no counts"
echo "$counts"
[ "$rc" = 0 ] || fail "the Cyclone client saw acknowledged queries that never closed: $counts"
Q="$WORK/run/queries-1.csv"
n=$(( $(wc -l < "$Q") - 1 ))
[ "$n" -ge 1 ] || fail "no query in the run"
read -r answered acked closed < <(echo "$counts" | sed 's/.*answered \([0-9]*\) acked \([0-9]*\) closed \([0-9]*\).*/\1 \2 \3/')
[ "$answered" = "$n" ] && [ "$acked" = "$n" ] && [ "$closed" = "$n" ] ||
  fail "$n queries in the run, the Cyclone client: $counts"
python3 - "$Q" <<'PY' || fail "a rating in queries-1.csv is not the Cyclone client's"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
sys.exit(0 if all(r["expert"] == "cyclone" and r["client"] == "cyclone" for r in rows) else 1)
PY
same_summary "$WORK/inproc/summary.json" "$WORK/run/summary.json"
echo "cyclone_expert: $n queries rated from Cyclone DDS, each seen closed; result = in-process"
