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
code=$(timeout "$TIMEOUT" docker wait "$policy") ||
  { echo "collect: the policy of $PROJECT did not finish within $TIMEOUT s" >&2; exit 1; }
if [ "$code" != 0 ]; then
  docker logs --tail 20 "$policy" >&2
  echo "collect: the policy of $PROJECT exited with code $code" >&2
  exit 1
fi
mkdir -p "$(dirname "$DEST")"
rm -rf "$DEST"
docker cp "$policy:/data/$EXPERIMENT" "$DEST"
echo "collect: $DEST/summary.json"
