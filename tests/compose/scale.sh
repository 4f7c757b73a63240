#!/usr/bin/env bash
# --scale worker=4: every one of the four worker containers executes rollouts, and the result is
# the one of a single worker. Both wall times are printed (docs/DEPLOY.md records them; timing is
# not asserted: this machine's cores are shared).
source "$(dirname "$0")/compose_lib.sh" "$@"
CONFIG=five_link_pi.txtpb
# Enough work per rollout for workers to matter: a 0.2 ms ODE step (5x the default's work).
export ARL_SET='total_rollouts: 200 task { five_link { time_step: 0.0002 } }'
run() {  # run N: the experiment with N workers, into $WORK/wN
  ARL_CONFIG=/opt/arl/configs/$CONFIG ARL_MIN_WORKERS=$1 up --scale worker="$1"
  collect "$WORK/w$1"
  "${COMPOSE[@]}" stop -t 2 worker > /dev/null 2>&1  # workers print their counts as they leave
  worker_rollouts > "$WORK/w$1.rollouts"
  "${COMPOSE[@]}" down -v -t 2 > /dev/null 2>&1
}
run 1
run 4
same_summary "$WORK/w1/summary.json" "$WORK/w4/summary.json"
[ "$(wc -l < "$WORK/w4.rollouts")" = 4 ] || fail "expected 4 worker counts: $(cat "$WORK/w4.rollouts")"
while read -r n; do [ "$n" -gt 0 ] || fail "a worker of 4 got no work: $(tr '\n' ' ' < "$WORK/w4.rollouts")"; done < "$WORK/w4.rollouts"
echo "compose scale: 1 worker $(json_get "$WORK/w1/summary.json" "['wall_seconds']") s," \
  "4 workers $(json_get "$WORK/w4/summary.json" "['wall_seconds']") s" \
  "(rollouts per worker: $(tr '\n' ' ' < "$WORK/w4.rollouts"))"
