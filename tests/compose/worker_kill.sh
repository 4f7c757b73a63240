#!/usr/bin/env bash
# `docker kill` of a worker container mid-run: the policy moves its rollouts to the other worker
# and the experiment ends with the in-process result.
source "$(dirname "$0")/compose_lib.sh" "$@"
CONFIG=five_link_pi.txtpb
"$BIN/arl" experiment "$SRC/configs/$CONFIG" --out "$WORK/inproc" --no-progress > /dev/null
ARL_CONFIG=/opt/arl/configs/$CONFIG ARL_MIN_WORKERS=2 up --scale worker=2
victim=$(container worker 2)
# Mid-run: once the victim has done some rollouts (0.3 s of CPU; a whole run is several seconds).
wait_cpu "$victim" 0.3 120
docker kill "$victim" > /dev/null
is_running "$(container policy)" || fail "the policy had finished before the kill: not mid-run"
collect "$WORK/compose"
[ "$(docker inspect -f '{{.State.ExitCode}}' "$victim")" = 137 ] || fail "the victim was not killed"
same_summary "$WORK/inproc/summary.json" "$WORK/compose/summary.json"
cmp "$WORK/inproc/seed-1.csv" "$WORK/compose/seed-1.csv" || fail "seed-1.csv differs"
echo "compose worker_kill: a worker killed mid-run, result = in-process"
