#!/usr/bin/env bash
# The RewardRequest / RewardReply exchange attacked WITHOUT DDS Security: arl-intruder answers
# every RewardRequest at once with a RewardReply giving every episode a reward of -1000 (racing
# the reward service, which is waiting for the expert), and sends the reward service a forged
# request for the next iteration (other episodes) before the policy does. The point-0 checks
# that stop it: the policy takes replies only from the participant that publishes the
# experiment's ModelStatus (the reward service), the reward service takes requests only from the
# policy service's participant (the first requester, while it lives). The result equals the
# in-process run; the refusals are counted and shown by `arl status`.
source "$(dirname "$0")/../integration/lib.sh" "$@"
source "$(dirname "$0")/attack_lib.sh"
CFG="$SRC/configs/five_link_pi.txtpb"
SET="total_rollouts: 300"
inproc inproc "$CFG" "$SET"

E=fake-rewards
start intruder "$BIN/arl-intruder" --domain $DOMAIN --experiment $E --fake-replies -1000 \
  --forge-requests
attacked_run attacked $E "$CFG" "$SET" --workers 2
stop_intruder intruder

replies=$(intruder_get intruder "['replies_sent']")
forged=$(intruder_get intruder "['requests_forged']")
[ "$replies" -gt 0 ] && [ "$forged" -gt 0 ] ||
  fail "the intruder saw no RewardRequest to answer or forge (set-up broken?)"
same_summary "$WORK/inproc/summary.json" "$WORK/attacked/summary.json"
cmp "$WORK/inproc/seed-1.csv" "$WORK/attacked/seed-1.csv" || fail "the CSV differs under attack"
grep -q "RewardReply for iteration .* from another participant than the reward service refused" \
  "$WORK/attacked.log" || fail "arl-policy logged no refused reply"
grep -q "RewardRequest for iteration .* from another participant than the policy service" \
  "$WORK/attacked.log" || fail "arl-reward logged no refused request"
n_reply=$(rejected_count "$WORK/attacked-status.log" reply_other_participant)
n_request=$(rejected_count "$WORK/attacked-status.log" request_other_participant)
[ "$n_reply" -gt 0 ] || { tail -20 "$WORK/attacked-status.log"; fail "arl status shows no reply_other_participant"; }
[ "$n_request" -gt 0 ] || { tail -20 "$WORK/attacked-status.log"; fail "arl status shows no request_other_participant"; }
echo "fake_rewards: intruder sent $replies fabricated replies and $forged forged requests;" \
  "arl status counted $n_reply reply_other_participant, $n_request request_other_participant;" \
  "result equals the in-process run"
echo "fake_rewards: 1 passed, 0 failed"
