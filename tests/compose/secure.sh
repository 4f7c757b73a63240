#!/usr/bin/env bash
# The secure compose variant (deploy/docker-compose.secure.yml): DDS Security across containers,
# discovery by initial peers at fixed addresses (no Discovery Server: Fast DDS 2.9 cannot secure
# one). The five-link experiment over reward, policy, 2 workers and the expert, each in its
# container with its own identity, gives the in-process summary.json and CSVs; while it runs, a
# container on the same network without credentials sees no experiment, and one with the status
# identity does.
ARL_COMPOSE_FILE="$(cd "$(dirname "$0")/../.." && pwd)/deploy/docker-compose.secure.yml"
source "$(dirname "$0")/compose_lib.sh" "$@"
CONFIG=five_link_pi.txtpb
SET='seed: 1'
"$BIN/arl" experiment "$SRC/configs/$CONFIG" --set "$SET" --out "$WORK/inproc" --no-progress \
  > /dev/null
PKI="$WORK/pki"
"$BIN/arl-make-pki" "$PKI" reward policy worker-1 expert-programmed status > "$WORK/pki.log" 2>&1 ||
  { cat "$WORK/pki.log"; fail "make-pki"; }
chown -R 10001:10001 "$PKI/reward" "$PKI/policy" "$PKI/worker-1" "$PKI/expert-programmed" \
  "$PKI/status"
export ARL_PKI=$PKI
ARL_CONFIG=/opt/arl/configs/$CONFIG ARL_SET=$SET ARL_MIN_WORKERS=2 up --scale worker=2

# A container on the experiment's network, told the services' addresses: with no identity it
# discovers nothing; with the status identity it sees the running experiment.
peers="$ARL_NET.10,$ARL_NET.11,$ARL_NET.12"
look() {  # look NAME [--security DIR]: `arl status` from a fresh container on the network
  local name=$1; shift
  docker run --rm --network "${PROJECT}_arl" -e ARL_DDS_INTERFACES=eth0 \
    -e FASTDDS_BUILTIN_TRANSPORTS=UDPv4 -e ARL_DDS_PEERS="$peers" "$@" "$IMAGE" \
    arl status --domain 0 --wait 4 ${SECURITY:+--security /run/arl/security} \
    > "$WORK/status-$name.txt" 2>&1 || true
}
policy=$(container policy)
wait_cpu "$policy" 0.3 60  # the experiment is under way
# Both at once: the secured look finding the experiment running shows that the open one, over
# the same seconds, had a running experiment to find.
SECURITY=1 look status -v "$PKI/status:/run/arl/security:ro" &
look open &
wait
grep -q "experiment $PROJECT (five_link) running" "$WORK/status-status.txt" ||
  { cat "$WORK/status-status.txt"; cfail "the status identity did not see the running experiment"; }
grep -q "experiment $PROJECT " "$WORK/status-open.txt" &&
  { cat "$WORK/status-open.txt"; cfail "a participant without credentials saw the secure experiment"; }

collect "$WORK/compose"
same_summary "$WORK/inproc/summary.json" "$WORK/compose/summary.json"
cmp "$WORK/inproc/seed-1.csv" "$WORK/compose/seed-1.csv" || fail "seed-1.csv differs"
cmp "$WORK/inproc/queries-1.csv" "$WORK/compose/queries-1.csv" || fail "queries-1.csv differs"
for c in $("${COMPOSE[@]}" ps -q); do
  # Not `docker logs | grep -q`: grep leaves at the first line, docker logs then dies of SIGPIPE
  # writing the rest, and pipefail took that for a container that did not run secured.
  docker logs "$c" > "$WORK/container.txt" 2>&1 || cfail "no logs of container $c"
  grep -q "DDS Security on: identity CN=" "$WORK/container.txt" || cfail "container $c did not run secured"
done
echo "compose secure: $CONFIG ($SET) over 5 secured containers, initial peers = in-process" \
  "($(json_get "$WORK/compose/summary.json" "['wall_seconds']") s); unsecured look: nothing"
