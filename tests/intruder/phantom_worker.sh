#!/usr/bin/env bash
# Attack 3 of issue 11 against the system WITHOUT DDS Security: arl-intruder announces a
# WorkerStatus with no real worker behind it.
# 1. The phantom answers with fabricated results. It is a participant with a worker id of its
#    own, so the sender checks let its results through; what stops it is the audit: the policy
#    service re-executes every result of a new worker's probation (and a random tenth later), the
#    phantom's first result differs from the re-execution, it is rejected
#    (result_audit_mismatch), the episode runs again on a real worker and the phantom is
#    quarantined. The result equals the in-process run of the same seed.
# 2. The phantom never answers (--silent): its requests time out, move to the real worker, and
#    after two time-outs without a single result it is quarantined (result_timeout).
# 3. A phantom announcing the REAL worker's id (while that worker is alive) is refused
#    (status_worker_id_taken) and gets no request.
# What point 0 cannot stop without security: a phantom that computes the true outcomes is a
# worker (harmless to the result); a phantom that claims to be a robot (WORKER_HARDWARE) is not
# audited, as a robot's rollout cannot be re-run here -- hardware workers must be authenticated
# (DDS Security, per-role permissions) before they are trusted.
source "$(dirname "$0")/../integration/lib.sh" "$@"
source "$(dirname "$0")/attack_lib.sh"
CFG="$SRC/configs/five_link_pi.txtpb"
SET="total_rollouts: 300"
inproc inproc "$CFG" "$SET"

# 1. Fabricating phantom, under `arl run`.
E=phantom
start phantom "$BIN/arl-intruder" --domain $DOMAIN --experiment $E --phantom-worker $E-ghost
attacked_run fabricating $E "$CFG" "$SET" --workers 1
stop_intruder phantom
got=$(intruder_get phantom "['requests_to_phantom']")
[ "$got" -gt 0 ] || fail "the phantom was never sent a request (set-up broken?)"
same_summary "$WORK/inproc/summary.json" "$WORK/fabricating/summary.json"
n=$(rejected_count "$WORK/fabricating-status.last" result_audit_mismatch)
[ "$n" -gt 0 ] || { cat "$WORK/fabricating-status.last"; fail "no result_audit_mismatch in arl status"; }
grep -q "worker $E-ghost quarantined" "$WORK/fabricating-status.last" ||
  { cat "$WORK/fabricating-status.last"; fail "arl status does not show the phantom quarantined"; }
echo "phantom_worker: fabricating phantom got $got request(s), $n rejected by the audit, quarantined"

# 2. Silent phantom, services started one by one (a short rollout time-out keeps the test short).
E=silent
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG"
start expert "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $E "$CFG"
start ghost "$BIN/arl-intruder" --domain $DOMAIN --experiment $E --phantom-worker $E-ghost --silent
start w1 "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
sleep 1  # both announced: the phantom is among the workers from the start
# timeout: a run a phantom stalls fails the test instead of hanging it.
start policy timeout 200 "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" \
  --out "$WORK/silent" --min-workers 2 --rollout-timeout 2 --no-progress
wait "$PID_policy" || fail "arl-policy failed with a silent phantom"
stop_intruder ghost
got=$(intruder_get ghost "['requests_to_phantom']")
[ "$got" -gt 0 ] || fail "the silent phantom was never sent a request (set-up broken?)"
same_summary "$WORK/inproc/summary.json" "$WORK/silent/summary.json"
grep -q "worker $E-ghost quarantined: 2 requests timed out" "$WORK/policy.log" ||
  fail "the silent phantom was not quarantined"
echo "phantom_worker: silent phantom got $got request(s), timed out, quarantined"

# 3. A phantom claiming the live real worker's id, once the policy service works with it (an
#    impostor that comes first takes the id: a denial of service, not a wrong result -- its
#    results fail the audit and the id is quarantined; only authentication closes that).
E=impostor
LONG="total_rollouts: 1200"
inproc inproc-long "$CFG" "$LONG"
start reward3 "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG"
start expert3 "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $E "$CFG"
start iw1 "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
start policy3 timeout 200 "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$LONG" \
  --out "$WORK/impostor" --no-progress
deadline=$(( $(date +%s) + 60 ))
until "$BIN/arl" status --domain $DOMAIN --wait 0.3 > "$WORK/status.log" 2>&1 &&
  grep "experiment $E" "$WORK/status.log" | grep -qE "iteration ([2-9]|[1-9][0-9])"; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the impostor experiment did not get going"
done
kill -0 "$PID_policy3" 2>/dev/null || fail "the experiment ended before the impostor came"
start imp "$BIN/arl-intruder" --domain $DOMAIN --experiment $E --phantom-worker $E-w1
wait "$PID_policy3" || fail "arl-policy failed with an impostor"
stop_intruder imp
same_summary "$WORK/inproc-long/summary.json" "$WORK/impostor/summary.json"
grep -q "rejected (status_worker_id_taken" "$WORK/policy3.log" ||
  fail "the impostor's WorkerStatus was not rejected"
echo "phantom_worker: 3 passed, 0 failed"
