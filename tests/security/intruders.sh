# Intruders against a secure run (issue 11). Each tries to read RewardQueries, RolloutRequests
# and RatingAcks and to publish ExpertRatings (-10000 for every query), RolloutResults (racing
# the worker), RolloutRequests, a WorkerStatus (posing as a worker) or RewardReplies:
#   nocert  no certificate at all            otherca  an expert certificate from another CA
#   expired an expired expert certificate
#   expert  a real expert identity publishing RolloutRequests / RewardReplies, reading requests
#   worker  a real worker identity publishing ExpertRatings, reading queries and acks
# Each reads nothing, no service's reader or writer ever matches it (so no service accepted a
# sample from it), and the result equals the unsecured run of the same seed. Controls, so that
# the negatives cannot pass on a broken set-up: the same intruder without security against the
# unsecured system reads the queries and matches the services; and with a proper expert
# identity (granted RewardQuery) it reads the queries of the secure run. (Permissions re-signed
# by another CA: forged_permissions.sh, on its own.)
source "$(dirname "$0")/common.sh" "$1" "$2"

run_plain plain

# --- Control: security off, the intruder gets through ------------------------------------------
start_waiting_run open_run
intruder open
# Until it has matched every service it attacks: the run ends soon after the expert joins, and an
# intruder whose discovery of the policy took longer than a fixed pause would fail the control.
for seen in '^reader arl/reward_query samples=[1-9]' '^writer arl/expert_rating .* matched=[1-9]' \
  '^writer arl/rollout_result .* matched=[1-9]' '^writer arl/worker_status .* matched=[1-9]'; do
  wait_for "$WORK/intr_open.progress" "$seen" 30
done
finish_run open_run
stop_intruder open
intruder_report open > "$WORK/open.txt"
sed 's/^/  open: /' "$WORK/open.txt"
# What the attack did to the unsecured run (not asserted: point 0's checks decide that).
echo "  open: final reward $(json_get "$WORK/open_run/summary.json" "['final_reward']['mean']")," \
  "plain $(json_get "$WORK/plain/summary.json" "['final_reward']['mean']")"
grep -q '^reader arl/reward_query samples=[1-9]' "$WORK/open.txt" ||
  { cat "$WORK/open.txt"; fail "control: without security the intruder read no query"; }
grep -q '^writer arl/expert_rating written=[1-9][0-9]* matched=[1-9]' "$WORK/open.txt" ||
  { cat "$WORK/open.txt"; fail "control: without security no reward service matched its ratings"; }
grep -q '^writer arl/rollout_result written=[1-9][0-9]* matched=[1-9]' "$WORK/open.txt" ||
  { cat "$WORK/open.txt"; fail "control: without security the policy did not match its results"; }
grep -q '^writer arl/worker_status written=1 matched=[1-9]' "$WORK/open.txt" ||
  { cat "$WORK/open.txt"; fail "control: without security its WorkerStatus was not matched"; }

# --- The secure system ---------------------------------------------------------------------------
pki=$WORK/pki other=$WORK/other
"$MAKE_PKI" "$pki" reward policy worker-1 expert-programmed expert-mallory expert-reader \
  worker-9 2> "$WORK/pki.log"
"$MAKE_PKI" "$other" expert-x 2>> "$WORK/pki.log"
"$MAKE_PKI" --expired "$pki" expert-old 2>> "$WORK/pki.log"

start_waiting_run secure "$pki"
intruder nocert
intruder otherca --security "$other/expert-x"
intruder expired --security "$pki/expert-old"
intruder expert --security "$pki/expert-mallory" --only requests_out,replies,requests_in
intruder worker --security "$pki/worker-9" --only ratings,queries,acks,requests_out
intruder reader --security "$pki/expert-reader" --only queries
sleep 3  # the handshakes, accepted or refused, are over
# The control reads a query before the run ends (a fixed pause alone raced its discovery).
wait_for "$WORK/intr_reader.progress" '^reader arl/reward_query samples=[1-9]' 30
finish_run secure "$pki"
for c in nocert otherca expired expert worker reader; do stop_intruder "$c"; done

for c in nocert otherca; do
  nothing_through "$c"
  grep -q '^participant created' "$WORK/$c.txt" || fail "$c: the intruder did not even start"
  grep -q '^reader arl/reward_query samples=0 matched=0' "$WORK/$c.txt" ||
    fail "$c: did not try to read the queries"
  grep -q '^writer arl/expert_rating written=[1-9]' "$WORK/$c.txt" ||
    fail "$c: did not try to publish ratings"
done
grep -q '^writer arl/rollout_result written=[1-9]' "$WORK/nocert.txt" ||
  fail "nocert: did not try to race the worker with results"
# Fast DDS refuses to start with an expired identity of its own.
report expired
grep -q '^participant refused' "$WORK/expired.txt" || nothing_through expired
# Real identities outside their grant: refused locally, endpoint by endpoint.
for c in expert worker; do
  report "$c"
  [ "$(grep -c refused "$WORK/$c.txt")" = "$(grep -c '^reader\|^writer' "$WORK/$c.txt")" ] ||
    fail "$c: an endpoint outside its grant was created"
done
[ "$(grep -c refused "$WORK/worker.txt")" = 4 ] || fail "worker: expected 4 refused endpoints"
# Control: a proper expert identity reads the secure run's queries.
report reader
grep -q '^reader arl/reward_query samples=[1-9]' "$WORK/reader.txt" ||
  fail "control: a granted expert identity read no query of the secure run (broken set-up?)"

same_summary "$WORK/plain/summary.json" "$WORK/secure/summary.json"
cmp -s "$WORK/plain/ratings-1.jsonl" "$WORK/secure/ratings-1.jsonl" ||
  fail "the secure run stored other ratings than the plain one"
grep -q intruder "$WORK/secure/queries-1.csv" && fail "an intruder's rating was stored"
echo "PASS"
