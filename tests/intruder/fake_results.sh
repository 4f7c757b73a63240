#!/usr/bin/env bash
# Attack 2 of issue 11 against the system WITHOUT DDS Security: arl-intruder races the real
# workers, answering every RolloutRequest it sees at once with a fabricated RolloutResult that
# claims the addressed worker's id. The point-0 check that stops it: a result is accepted only
# from the participant that announced the worker id (its WorkerStatus writer's GUID prefix,
# recorded at discovery), for an episode assigned to that worker, once. So the experiment's
# result equals the in-process run of the same seed, and the rejections are counted and shown
# by `arl status` (result_wrong_participant).
# What it cannot stop without security: the intruder still READS every request (omega, seeds,
# task) -- the intruder's own report says so below; that is what DDS Security's encryption and
# read permissions close (the security tests).
source "$(dirname "$0")/../integration/lib.sh" "$@"
source "$(dirname "$0")/attack_lib.sh"
CFG="$SRC/configs/five_link_pi.txtpb"
SET="total_rollouts: 300"
inproc inproc "$CFG" "$SET"

E=fake-results
start intruder "$BIN/arl-intruder" --domain $DOMAIN --experiment $E --fake-results
attacked_run attacked $E "$CFG" "$SET" --workers 2
stop_intruder intruder

sent=$(intruder_get intruder "['results_sent']")
[ "$sent" -gt 0 ] || fail "the intruder saw no request to fake a result for (set-up broken?)"
read_requests=$(intruder_get intruder "['read'].get('arl/rollout_request', 0)")
# The true reward is the policy service's own rollout of the mean policy: no evaluation rollout
# goes to a worker (whose answer could be fabricated), so the requests are the 300 learning
# rollouts at most (the intruder may miss the first few, sent before its reader matched; with
# evaluation rollouts on workers there would be 315).
[ "$read_requests" -le 300 ] || fail "$read_requests rollout requests went out, more than the 300 learning rollouts"
same_summary "$WORK/inproc/summary.json" "$WORK/attacked/summary.json"
cmp "$WORK/inproc/seed-1.csv" "$WORK/attacked/seed-1.csv" || fail "the CSV differs under attack"
n=$(rejected_count "$WORK/attacked-status.last" result_wrong_participant)
[ "$n" -gt 0 ] || { cat "$WORK/attacked-status.last"; fail "arl status shows no result_wrong_participant rejection"; }
grep -q "rejected (result_wrong_participant" "$WORK/attacked.log" ||
  fail "arl-policy logged no rejected result"
echo "fake_results: intruder sent $sent fabricated results (read $read_requests requests);" \
  "arl status counted $n result_wrong_participant; result equals the in-process run"
echo "fake_results: 1 passed, 0 failed"
