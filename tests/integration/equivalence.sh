#!/usr/bin/env bash
# `arl run` with 1 and 3 workers gives the summary.json and CSV of the in-process runner,
# on the via-point task, on the ODE five-link task and in vanilla mode (more than 10 episodes and queries, so
# the keyed topics run past Fast DDS's default of 10 instances).
source "$(dirname "$0")/lib.sh" "$@"
check() {
  local name=$1; shift
  "$BIN/arl" experiment "$@" --out "$WORK/$name-inproc" --no-progress > /dev/null
  for n in 1 3; do
    "$BIN/arl" run "$@" --workers $n --domain $DOMAIN --out "$WORK/$name-run$n" --no-progress \
      > "$WORK/$name-run$n.log" 2>&1 || { cat "$WORK/$name-run$n.log"; fail "arl run $name $n"; }
    same_summary "$WORK/$name-inproc/summary.json" "$WORK/$name-run$n/summary.json"
    cmp "$WORK/$name-inproc/seed-1.csv" "$WORK/$name-run$n/seed-1.csv" || fail "$name CSV, $n workers"
    cmp "$WORK/$name-inproc/queries-1.csv" "$WORK/$name-run$n/queries-1.csv" ||
      fail "$name queries CSV, $n workers"
  done
}
check via2 "$SRC/configs/via2_budget20.txtpb"
check five "$SRC/configs/five_link_pi.txtpb" --set 'total_rollouts: 400'
# Vanilla RL over DDS: the expert rates every rollout (100 queries, each its own instance).
check vanilla "$SRC/configs/five_link_vanilla.txtpb" --set 'total_rollouts: 100'
# The same with the shipped XML profiles in force.
FASTRTPS_DEFAULT_PROFILES_FILE="$SRC/deploy/fastdds-profiles.xml" check xml "$SRC/configs/via1_budget10.txtpb"
q=$(json_get "$WORK/five-run3/summary.json" "['queries']['max']")
python3 -c "import sys; sys.exit(0 if float('$q') > 10 else 1)" || fail "only $q queries: need > 10"
echo "equivalence: 8 passed, 0 failed"
