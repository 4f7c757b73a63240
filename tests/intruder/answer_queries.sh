#!/usr/bin/env bash
# Attack 1 of issue 11 against the system WITHOUT DDS Security: arl-intruder answers every
# RewardQuery at once with a rating of its own.
# 1. What point 0 CANNOT stop (asserted, so that the secure tests' negative cases cannot pass
#    because of a broken set-up): rating under a name of its own, the intruder is a discovered
#    participant -- on an open domain a discovered participant IS a participant -- and its
#    ratings win queries and are stored. Only authentication and per-role permissions (DDS
#    Security: only an expert identity may write ExpertRating) close this.
# 2. What point 0 stops: rating AS the real expert. An expert_id belongs to the participant
#    that first rated with it while that participant's rating writer stays matched; the
#    intruder's ratings under it are refused unacknowledged and counted
#    (rating_expert_id_taken in `arl status`), and the result equals the in-process run.
source "$(dirname "$0")/../integration/lib.sh" "$@"
source "$(dirname "$0")/attack_lib.sh"
CFG="$SRC/configs/five_link_pi.txtpb"
SET="total_rollouts: 1200"
inproc inproc "$CFG" "$SET"

# 1. The open door: the intruder as an expert of its own.
E=open-door
start intruder "$BIN/arl-intruder" --domain $DOMAIN --experiment $E --answer-queries 0
attacked_run open "$E" "$CFG" "$SET" --workers 2
stop_intruder intruder
won=$(intruder_get intruder "['acks']['accepted']")
[ "$won" -gt 0 ] || fail "the intruder's ratings were never accepted: the control is broken"
if diff <(grep -v wall_seconds "$WORK/inproc/summary.json") \
  <(grep -v wall_seconds "$WORK/open/summary.json") > /dev/null; then
  echo "answer_queries: (the intruder's $won ratings left the result unchanged)"
fi
echo "answer_queries: without security the intruder won $won queries as 'intruder' (expected: only DDS Security stops it)"
# Nor can point 0 stop reading: the intruder read samples of every topic of the experiment
# (queries, trajectories, omega, every expert's acks...). Encryption and read permissions do.
for topic in worker_status rollout_request rollout_result reward_request reward_reply \
  reward_query expert_rating rating_ack experiment_status model_status; do
  n=$(intruder_get intruder "['read'].get('arl/$topic', 0)")
  [ "$n" -gt 0 ] || fail "the intruder read nothing on arl/$topic: the control is broken"
done
echo "answer_queries: the intruder read every topic: $(intruder_get intruder "['read']")"

# 2. Impersonation of the real expert, once it has rated.
E=impostor
"$BIN/arl" run "$CFG" --set "$SET" --domain $DOMAIN --experiment $E --out "$WORK/impostor" \
  --workers 2 --no-progress > "$WORK/impostor.log" 2>&1 &
run_pid=$!
PIDS+=("$run_pid")
deadline=$(( $(date +%s) + 60 ))
until "$BIN/arl" status --domain $DOMAIN --wait 0.3 > "$WORK/status.log" 2>&1 &&
  grep -qE "reward model: ([1-9]|[1-9][0-9]+) ratings" "$WORK/status.log"; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the expert did not rate"
done
kill -0 $run_pid 2>/dev/null || fail "the experiment ended before the impostor came"
start imp "$BIN/arl-intruder" --domain $DOMAIN --experiment $E --answer-queries 0 \
  --expert-id programmed
: > "$WORK/impostor-status.last"
while kill -0 $run_pid 2>/dev/null; do
  "$BIN/arl" status --domain $DOMAIN --wait 0.5 > "$WORK/status.tmp" 2>&1 || true
  # Only a whole snapshot: within --wait, a slow machine may hear the experiment's status but
  # not yet the reward model's (with its rejection counts), and the last one would say none.
  grep -q "experiment $E " "$WORK/status.tmp" && grep -q "reward model: " "$WORK/status.tmp" &&
    cp "$WORK/status.tmp" "$WORK/impostor-status.last"
done
wait $run_pid || fail "arl run failed with an impostor"
stop_intruder imp
# (Acks name the expert_id, not the participant: the ones the impostor reads under
# 'programmed' are the real expert's. What was kept shows in the result and the counts.)
sent=$(intruder_get imp "['ratings_sent']")
[ "$sent" -gt 0 ] || fail "the impostor saw no query (set-up broken?)"
same_summary "$WORK/inproc/summary.json" "$WORK/impostor/summary.json"
cmp "$WORK/inproc/seed-1.csv" "$WORK/impostor/seed-1.csv" || fail "the CSV differs under impersonation"
n=$(rejected_count "$WORK/impostor-status.last" rating_expert_id_taken)
[ "$n" -gt 0 ] || { cat "$WORK/impostor-status.last"; fail "arl status shows no rating_expert_id_taken"; }
grep -q "as 'programmed' refused" "$WORK/impostor.log" || fail "arl-reward logged no refused rating"
echo "answer_queries: the impostor sent $sent ratings as 'programmed'; $n refused and counted; result equals the in-process run"
echo "answer_queries: 2 passed, 0 failed"
