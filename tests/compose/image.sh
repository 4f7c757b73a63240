#!/usr/bin/env bash
# Builds ARL's image from this build (and the base image if it is missing: nothing is pulled),
# then checks what a deployment relies on: it runs as a non-root user, its HEALTHCHECK tells a
# role with a DDS participant (healthy) from a process without one (unhealthy), `docker stop`
# ends a service cleanly (exit 0, its entities deleted) within 2 s, and no shared memory is used.
# Also the ctest fixture that the other compose tests require.
source "$(dirname "$0")/../integration/lib.sh" "$@"
IMAGE=${ARL_TEST_IMAGE:-arl:latest}
CONTAINERS=()
docker_cleanup() { for c in "${CONTAINERS[@]:-}"; do [ -n "$c" ] && docker rm -f -v "$c" > /dev/null 2>&1 || true; done; }
eval "lib_$(declare -f cleanup)"
cleanup() { [ "$BASHPID" = "$LIB_MAIN_PID" ] || return 0; docker_cleanup; lib_cleanup; }
trap cleanup EXIT

"$SRC/deploy/docker/build-image.sh" "$BIN/.." "$IMAGE" 2>&1 | tee "$WORK/build.log" || fail "image build"
grep -q "^build-image: $IMAGE" "$WORK/build.log" || fail "build-image.sh reported nothing"

uid=$(docker run --rm "$IMAGE" id -u)
[ "$uid" != 0 ] || fail "the image runs as root"

# healthy: a worker whose participant is up (on the container's interface).
w=$(docker run -d -e ARL_DDS_INTERFACES=eth0 --health-interval 1s --health-start-period 0s \
      "$IMAGE" arl-sim-worker --domain "$DOMAIN" --worker-id image-test)
CONTAINERS+=("$w")
# unhealthy: the image's health check on a process with no DDS participant.
s=$(docker run -d --health-interval 1s --health-start-period 0s --health-retries 1 "$IMAGE" sleep 60)
CONTAINERS+=("$s")
health() { docker inspect -f '{{.State.Health.Status}}' "$1"; }
deadline=$(( $(date +%s) + 30 ))
until [ "$(health "$w")" = healthy ] && [ "$(health "$s")" = unhealthy ]; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "health: worker $(health "$w"), sleeper $(health "$s")"
  sleep 0.2
done

# No shared memory: nothing of Fast DDS in /dev/shm (UDP only, no data-sharing).
shm=$(docker exec "$w" ls -A /dev/shm)
[ -z "$shm" ] || fail "shared-memory files in the worker container: $shm"

# docker stop: SIGTERM, then the kill after 2 s. The worker must leave by itself, well before.
t0=$(date +%s%N)
docker stop -t 2 "$w" > /dev/null
ms=$(( ($(date +%s%N) - t0) / 1000000 ))
code=$(docker inspect -f '{{.State.ExitCode}}' "$w")
[ "$code" = 0 ] || fail "the worker exited with $code on SIGTERM (137: killed after the 2 s grace)"
docker logs "$w" > "$WORK/worker-container.txt" 2>&1 || fail "no logs of the worker container"
grep -q "image-test: executed 0 rollouts" "$WORK/worker-container.txt" || fail "no clean shutdown line"
[ "$ms" -lt 2000 ] || fail "docker stop took $ms ms"
# The Discovery Server leaves on SIGINT (compose's stop_signal for it); with SIGTERM it is killed.
d=$(docker run -d --stop-signal SIGINT "$IMAGE" fast-discovery-server -i 0 -l 0.0.0.0 -p 11811)
CONTAINERS+=("$d")
sleep 0.5
t0=$(date +%s%N)
docker stop -t 2 "$d" > /dev/null
dms=$(( ($(date +%s%N) - t0) / 1000000 ))
[ "$(docker inspect -f '{{.State.ExitCode}}' "$d")" = 0 ] || fail "the Discovery Server did not stop on SIGINT"
[ "$dms" -lt 2000 ] || fail "docker stop of the Discovery Server took $dms ms"
size=$(docker image inspect -f '{{.Size}}' "$IMAGE")
echo "image: $IMAGE $((size / 1000000)) MB, uid $uid, healthy/unhealthy ok, docker stop $ms ms" \
  "(Discovery Server $dms ms), exit 0"
