#!/usr/bin/env bash
# A five-link experiment across containers (Discovery Server, reward, policy, 2 workers, expert,
# each its own container on the compose network) gives the in-process summary.json and CSVs.
source "$(dirname "$0")/compose_lib.sh" "$@"
CONFIG=five_link_pi.txtpb
"$BIN/arl" experiment "$SRC/configs/$CONFIG" --out "$WORK/inproc" --no-progress > /dev/null
ARL_CONFIG=/opt/arl/configs/$CONFIG ARL_MIN_WORKERS=2 up --scale worker=2
collect "$WORK/compose"
same_summary "$WORK/inproc/summary.json" "$WORK/compose/summary.json"
cmp "$WORK/inproc/seed-1.csv" "$WORK/compose/seed-1.csv" || fail "seed-1.csv differs"
cmp "$WORK/inproc/queries-1.csv" "$WORK/compose/queries-1.csv" || fail "queries-1.csv differs"
echo "compose equivalence: $CONFIG over 6 containers = in-process" \
  "($(json_get "$WORK/compose/summary.json" "['wall_seconds']") s)"
