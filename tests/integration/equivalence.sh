#!/usr/bin/env bash
# `arl run` with 1 and 3 workers gives the summary.json and CSV of the in-process runner,
# on the via-point task, on the ODE five-link task, on the ODE grasping task (and its label report),
# on the throwing task and its contextual form, with the rules on the policy update
# (WEIGHT_UNCERTAINTY, EPD), and the per-iteration diagnostics alike
# and in vanilla mode (more than 10 episodes and queries, so the keyed topics run past Fast DDS's
# default of 10 instances).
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
    # The per-iteration diagnostics, from what the reward service reports (none for vanilla).
    if [ -e "$WORK/$name-inproc/diagnostics-1.csv" ]; then
      cmp "$WORK/$name-inproc/diagnostics-1.csv" "$WORK/$name-run$n/diagnostics-1.csv" ||
        fail "$name diagnostics CSV, $n workers"
    fi
  done
}
check via2 "$SRC/configs/via2_budget20.txtpb"
check five "$SRC/configs/five_link_pi.txtpb" --set 'total_rollouts: 400'
# The query rules on the policy update: the reward service's loop follows them as in process.
check wu "$SRC/configs/five_link_pi.txtpb" --set 'total_rollouts: 200' \
  --set 'acquisition: WEIGHT_UNCERTAINTY'
# EPD with the length scale capped at the iteration's spread (a refit each iteration).
check epd "$SRC/configs/via2_budget20.txtpb" --set 'acquisition: EPD' \
  --set 'reward_model { local_length_scale: 3 }'
grep -q '"acquisition": "WEIGHT_UNCERTAINTY"' "$WORK/wu-run3/summary.json" ||
  fail "the WEIGHT_UNCERTAINTY run did not say its rule"
# Vanilla RL over DDS: the expert rates every rollout (100 queries, each its own instance).
check vanilla "$SRC/configs/five_link_vanilla.txtpb" --set 'total_rollouts: 100'
# The grasping task (ODE hand, 3 iterations of 15): the programmed expert re-runs a queried grasp
# to grade it, and the policy service grades every rollout for the label report.
check grasp "$SRC/configs/grasp_box.txtpb" --set 'total_rollouts: 45'
for n in 1 3; do
  cmp "$WORK/grasp-inproc/labels-1.csv" "$WORK/grasp-run$n/labels-1.csv" || fail "grasp labels, $n workers"
  cmp "$WORK/grasp-inproc/grasp.json" "$WORK/grasp-run$n/grasp.json" || fail "grasp.json, $n workers"
done
up=$(json_get "$WORK/grasp-run3/grasp.json" "['per_seed'][0]['final_upright']")
[ "$up" -gt 0 ] || fail "grasp over DDS: no upright grasp in the last iteration ($up): a report of nothing"
# The throwing task, and its contextual form: each episode's basket is drawn from its id, sent
# to the worker as its context, and carried in the outcome the reward model rates.
check throw "$SRC/configs/throw_pi.txtpb" --set 'total_rollouts: 200'
check throwctx "$SRC/configs/throw_contextual.txtpb" --set 'total_rollouts: 200'
# A joint failure would run on the intact hand over DDS: refused before any service starts.
if "$BIN/arl" run "$SRC/configs/grasp_box_joint_failure.txtpb" --domain $DOMAIN --out "$WORK/jf" \
     --no-progress > "$WORK/jf.log" 2>&1; then fail "arl run accepted a joint failure"; fi
grep -q "task.grasp.joint_failure' runs in process only" "$WORK/jf.log" || { cat "$WORK/jf.log"; fail "joint failure: no reason given"; }
# The same with the shipped XML profiles in force.
FASTRTPS_DEFAULT_PROFILES_FILE="$SRC/deploy/fastdds-profiles.xml" check xml "$SRC/configs/via1_budget10.txtpb"
[ -e "$WORK/wu-run3/diagnostics-1.csv" ] || fail "arl run wrote no diagnostics"
grep -q ',settled,' "$WORK/wu-run3/diagnostics-1.csv" || fail "the rule's loop never settled"
q=$(json_get "$WORK/five-run3/summary.json" "['queries']['max']")
python3 -c "import sys; sys.exit(0 if float('$q') > 10 else 1)" || fail "only $q queries: need > 10"
echo "equivalence: 20 passed, 0 failed"
