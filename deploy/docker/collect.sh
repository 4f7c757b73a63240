#!/usr/bin/env bash
# Waits for the policy container of a compose experiment to finish, then copies its experiment
# directory (summary.json, CSV, SVG) out of the outputs volume.
# Usage: deploy/docker/collect.sh PROJECT DEST [EXPERIMENT] [TIMEOUT_SECONDS]
#   PROJECT: the compose project (-p); EXPERIMENT defaults to PROJECT; TIMEOUT defaults to 600.
set -euo pipefail
PROJECT=$1
DEST=$2
EXPERIMENT=${3:-$PROJECT}
TIMEOUT=${4:-600}
# ARL_COMPOSE_FILE: another compose file of the experiment (docker-compose.secure.yml).
COMPOSE=(docker-compose -f "${ARL_COMPOSE_FILE:-$(cd "$(dirname "$0")/.." && pwd)/docker-compose.yml}"
         -p "$PROJECT")
policy=$("${COMPOSE[@]}" ps -q policy)
[ -n "$policy" ] || { echo "collect: project $PROJECT has no policy container" >&2; exit 1; }
deadline=$(( $(date +%s) + TIMEOUT ))
# A policy that crashed is started again by its restart policy (docker-compose.yml): its exit
# code is not the experiment's end, so wait again while Docker restarts it.
while :; do
  left=$(( deadline - $(date +%s) ))
  code=$( [ "$left" -gt 0 ] && timeout "$left" docker wait "$policy") ||
    { echo "collect: the policy of $PROJECT did not finish within $TIMEOUT s" >&2; exit 1; }
  [ "$code" != 0 ] || break
  sleep 1
  state=$(docker inspect -f '{{.State.Restarting}} {{.State.Running}}' "$policy")
  [ "$state" != "false false" ] || break
  echo "collect: the policy of $PROJECT exited with code $code; Docker restarts it" >&2
done
if [ "$code" != 0 ]; then
  docker logs --tail 20 "$policy" >&2
  echo "collect: the policy of $PROJECT exited with code $code" >&2
  exit 1
fi
mkdir -p "$(dirname "$DEST")"
rm -rf "$DEST"
docker cp "$policy:/data/$EXPERIMENT" "$DEST"
echo "collect: $DEST/summary.json"
