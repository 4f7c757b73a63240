#!/usr/bin/env bash
# The expert's container is disconnected from the compose network for 20 s mid-run (its
# participant lease, 3 s, expires everywhere), then reconnected with its address: the pending
# queries reach it again and the experiment ends with the in-process result.
source "$(dirname "$0")/compose_lib.sh" "$@"
up_slow_five_link
expert=$(container expert)
policy=$(container policy)
network="${PROJECT}_arl"
ip=$(docker inspect -f "{{(index .NetworkSettings.Networks \"$network\").IPAddress}}" "$expert")
[ -n "$ip" ] || cfail "no address of the expert"
# Mid-run: the expert has answered a first query (`arl status` run inside its container, on the
# compose network), so it is part of the run; most queries are still to come (five_link_pi asks
# 7 in iteration 0 and the rest from iteration 9 on).
deadline=$(( $(date +%s) + 120 ))
until q=$(docker exec "$expert" arl status --domain 0 --wait 1 2> /dev/null |
            sed -n 's/.*, queries \([0-9]*\),.*/\1/p'); [ "${q:-0}" -ge 1 ]; do
  [ "$(date +%s)" -lt "$deadline" ] || cfail "no query answered within 120 s"
  sleep 0.1
done
docker network disconnect "$network" "$expert" || cfail "disconnect"
sleep 20
is_running "$policy" || cfail "the policy finished while the expert was away: the disconnect did not matter"
docker network connect --ip "$ip" "$network" "$expert" || cfail "reconnect"
collect "$WORK/compose"
same_summary "$WORK/inproc/summary.json" "$WORK/compose/summary.json"
cmp "$WORK/inproc/queries-1.csv" "$WORK/compose/queries-1.csv" || fail "queries-1.csv differs"
wall=$(json_get "$WORK/compose/summary.json" "['wall_seconds']")
python3 -c "import sys; sys.exit(0 if float('$wall') >= 20 else 1)" || fail "wall $wall s < 20 s"
echo "compose expert_disconnect: 20 s away, resumed, result = in-process (wall $wall s)"
