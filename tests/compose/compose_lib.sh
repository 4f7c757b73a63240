# Helpers of the compose tests: one experiment of deploy/docker-compose.yml in its own compose
# project (its own containers, network and volume), removed when the test ends, also on failure.
# Usage: source compose_lib.sh BIN_DIR SOURCE_DIR after choosing nothing: it sources lib.sh.
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh" "$@"
IMAGE=${ARL_TEST_IMAGE:-arl:latest}
docker image inspect "$IMAGE" > /dev/null 2>&1 ||
  fail "image $IMAGE missing: the compose.image test (ctest fixture) builds it"
# A project name unique to this run; the experiment id is the same.
PROJECT="arlt$(printf '%04x%04x' $$ $RANDOM)"
# ARL_COMPOSE_FILE (set before sourcing): another compose file, e.g. the secure variant.
export ARL_COMPOSE_FILE=${ARL_COMPOSE_FILE:-$SRC/deploy/docker-compose.yml}
COMPOSE=(docker-compose -f "$ARL_COMPOSE_FILE" -p "$PROJECT")
export ARL_IMAGE=$IMAGE ARL_EXPERIMENT=$PROJECT

# A /24 of 10.78.0.0/16 that no Docker network on this machine uses yet.
pick_subnet() {
  local used
  used=$(docker network ls -q | xargs -r docker network inspect \
           -f '{{range .IPAM.Config}}{{.Subnet}} {{end}}' 2>/dev/null || true)
  for _ in $(seq 50); do
    local s="10.78.$(( RANDOM % 250 + 1 )).0/24"
    case " $used " in *" $s "*) continue ;; esac
    echo "$s"
    return
  done
  fail "no free 10.78.x.0/24 subnet"
}
export ARL_SUBNET=$(pick_subnet)
export ARL_NET=${ARL_SUBNET%.0/24}  # its first three octets (the secure variant's fixed addresses)

compose_cleanup() {
  if [ "${KEEP_WORK:-0}" = 1 ]; then "${COMPOSE[@]}" logs --no-color > "$WORK/compose.log" 2>&1 || true; fi
  "${COMPOSE[@]}" down -v --remove-orphans -t 2 > /dev/null 2>&1 || true
}
eval "lib_$(declare -f cleanup)"
cleanup() { [ "$BASHPID" = "$LIB_MAIN_PID" ] || return 0; compose_cleanup; lib_cleanup; }
trap cleanup EXIT

# cfail MESSAGE: fail, with the last lines of every container's log.
cfail() {
  "${COMPOSE[@]}" logs --no-color --tail 15 > "$WORK/containers.log" 2>&1 || true
  fail "$*"
}

# up ARGS...: starts the experiment (docker-compose up -d ARGS) and returns at once.
up() { "${COMPOSE[@]}" up -d "$@" > "$WORK/up.log" 2>&1 || { cat "$WORK/up.log"; cfail "compose up"; }; }
# collect DEST [SECONDS]: waits for the policy to finish (200 s by default: a hung run then
# fails with the containers' logs inside ctest's 300 s) and copies its experiment directory.
collect() { "$SRC/deploy/docker/collect.sh" "$PROJECT" "$1" "$PROJECT" "${2:-200}" || cfail "collect"; }
# running SERVICE [INDEX]: the container id of a service.
container() { "${COMPOSE[@]}" ps -q "$1" | sed -n "${2:-1}p"; }
# up_slow_five_link: the fault tests' run. five_link_pi with rollouts of 2.5 times the work
# (0.4 ms ODE step) and one worker, so that the run outlasts a fault begun after the first
# answered query; its in-process result in $WORK/inproc first, to compare with.
up_slow_five_link() {
  CONFIG=five_link_pi.txtpb
  export ARL_SET='total_rollouts: 400 task { five_link { time_step: 0.0004 } }'
  "$BIN/arl" experiment "$SRC/configs/$CONFIG" --set "$ARL_SET" --out "$WORK/inproc" \
    --no-progress > /dev/null
  ARL_CONFIG=/opt/arl/configs/$CONFIG ARL_MIN_WORKERS=1 up --scale worker=1
}
is_running() { [ "$(docker inspect -f '{{.State.Running}}' "$1" 2>/dev/null)" = true ]; }
# cpu_seconds CONTAINER: CPU time of the container's main process so far (from the host's /proc).
cpu_seconds() {
  local pid; pid=$(docker inspect -f '{{.State.Pid}}' "$1")
  awk -v hz="$(getconf CLK_TCK)" '{print ($14 + $15) / hz}' "/proc/$pid/stat"
}
# wait_cpu CONTAINER SECONDS TIMEOUT: until the container's process has used SECONDS of CPU.
wait_cpu() {
  local deadline=$(( $(date +%s) + $3 ))
  until python3 -c "import sys; sys.exit(0 if $(cpu_seconds "$1") >= $2 else 1)"; do
    [ "$(date +%s)" -lt "$deadline" ] || cfail "container $1 used less than $2 s CPU in $3 s"
    is_running "$1" || cfail "container $1 stopped"
    sleep 0.05
  done
}
# worker_rollouts: "executed N rollouts" of each worker container that stopped cleanly, one a line.
worker_rollouts() {
  for c in $("${COMPOSE[@]}" ps -q worker); do
    docker logs "$c" 2>&1 | sed -n 's/.*executed \([0-9]*\) rollouts.*/\1/p'
  done
}
