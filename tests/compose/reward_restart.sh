#!/usr/bin/env bash
# `docker restart` of the reward service mid-run: it stops on SIGTERM, comes back with the same
# experiment store (the outputs volume), replays the iterations it had stored and the experiment
# ends with the in-process result. No rating is lost and none is stored twice: the store holds
# exactly the ratings of queries-1.csv, each once.
source "$(dirname "$0")/compose_lib.sh" "$@"
up_slow_five_link
reward=$(container reward)
policy=$(container policy)
deadline=$(( $(date +%s) + 120 ))
until q=$(docker exec "$reward" arl status --domain 0 --wait 1 2> /dev/null |
            sed -n 's/.*, queries \([0-9]*\),.*/\1/p'); [ "${q:-0}" -ge 1 ]; do
  [ "$(date +%s)" -lt "$deadline" ] || cfail "no query answered within 120 s"
  sleep 0.1
done
docker restart -t 2 "$reward" > /dev/null || cfail "docker restart"
is_running "$policy" || cfail "the policy had finished before the restart: not mid-run"
collect "$WORK/compose"
docker logs "$reward" > "$WORK/reward.log" 2>&1
replayed=$(sed -n 's/.*: \([0-9]*\) stored iteration(s) to replay.*/\1/p' "$WORK/reward.log" | tail -1)
[ "$(grep -c 'stored iteration(s) to replay' "$WORK/reward.log")" -ge 2 ] ||
  { tail "$WORK/reward.log"; fail "the reward service did not start twice on its store"; }
[ "${replayed:-0}" -ge 1 ] || { tail "$WORK/reward.log"; fail "the restarted service replayed nothing"; }
same_summary "$WORK/inproc/summary.json" "$WORK/compose/summary.json"
cmp "$WORK/inproc/queries-1.csv" "$WORK/compose/queries-1.csv" || fail "queries-1.csv differs"
# The store, read with the host's tools: one rating per query of the CSV, none twice.
python3 "$SRC/tests/integration/store_check.py" "$WORK/compose/store/experiment.sqlite" \
  "$WORK/compose/queries-1.csv" || fail "the store does not hold each rating once"
echo "compose reward_restart: restarted after $q answered queries, replayed $replayed iteration(s), result = in-process"
