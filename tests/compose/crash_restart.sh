#!/usr/bin/env bash
# Compose services come back by themselves (issue 21, item 4): the reward and the policy
# containers' processes are killed (SIGKILL from the host, as the kernel's OOM killer would) one
# after the other mid-run; Docker's restart policy starts each again on its store, nobody runs
# `docker-compose up`, and the experiment ends with the in-process result, every rating stored
# once. Their health checks (`arl status --holder`) say healthy again after the restart.
source "$(dirname "$0")/compose_lib.sh" "$@"
up_slow_five_link
reward=$(container reward)
policy=$(container policy)
answered() {
  docker exec "$reward" arl status --domain 0 --wait 1 2> /dev/null |
    sed -n 's/.*, queries \([0-9]*\),.*/\1/p'
}
until_answered() {  # N: waits until N queries are answered
  local deadline=$(( $(date +%s) + 120 )) q
  until q=$(answered); [ "${q:-0}" -ge "$1" ]; do
    [ "$(date +%s)" -lt "$deadline" ] || cfail "fewer than $1 queries answered within 120 s"
    sleep 0.2
  done
  echo "$q"
}
restarts() { docker inspect -f '{{.RestartCount}}' "$1"; }
# crash NAME CONTAINER: SIGKILL to its process from the host; waits until Docker restarted it.
crash() {
  local pid; pid=$(docker inspect -f '{{.State.Pid}}' "$2")
  kill -9 "$pid"
  local deadline=$(( $(date +%s) + 60 ))
  until [ "$(restarts "$2")" -ge 1 ] && is_running "$2"; do
    [ "$(date +%s)" -lt "$deadline" ] || cfail "$1 was not restarted by its policy within 60 s"
    sleep 0.2
  done
}
q1=$(until_answered 1)
crash reward "$reward"
is_running "$policy" || cfail "the policy had finished before the first crash: not mid-run"
q2=$(until_answered $((q1 + 2)))
crash policy "$policy"
# Healthy again: the restarted reward service holds its role on DDS.
docker exec "$reward" arl status --domain 0 --wait 3 --holder "$ARL_EXPERIMENT" --role reward \
  > "$WORK/health.txt" 2>&1 || { cat "$WORK/health.txt"; cfail "no live reward holder after the restart"; }
grep -q "reward held by arl-reward/$ARL_EXPERIMENT (pid 1 on " "$WORK/health.txt" ||
  { cat "$WORK/health.txt"; cfail "the holder is not the restarted reward service"; }
collect "$WORK/compose"
[ "$(restarts "$reward")" = 1 ] && [ "$(restarts "$policy")" = 1 ] ||
  cfail "restarts: reward $(restarts "$reward"), policy $(restarts "$policy"); expected 1 each"
docker logs "$reward" > "$WORK/reward.log" 2>&1
docker logs "$policy" > "$WORK/policy.log" 2>&1
[ "$(grep -c 'stored iteration(s) to replay' "$WORK/reward.log")" -ge 2 ] ||
  { tail "$WORK/reward.log"; fail "the reward service did not start twice on its store"; }
same_summary "$WORK/inproc/summary.json" "$WORK/compose/summary.json"
cmp "$WORK/inproc/queries-1.csv" "$WORK/compose/queries-1.csv" ||
  { diff "$WORK/inproc/queries-1.csv" "$WORK/compose/queries-1.csv" | head; fail "queries-1.csv differs"; }
python3 "$SRC/tests/integration/store_check.py" "$WORK/compose/store/experiment.sqlite" \
  "$WORK/compose/queries-1.csv" || fail "the store does not hold each rating once"
echo "compose crash_restart: reward killed after $q1 answered queries, policy after $q2; both restarted by Docker; result = in-process"
