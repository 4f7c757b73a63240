#!/usr/bin/env bash
# Builds ARL's image from the executables of a host build: makes the base image if it is missing
# (make-base-image.sh, cached), stages a small build context (executables, configs, profiles,
# health check) and runs `docker build` on deploy/docker/Dockerfile.
# Usage: deploy/docker/build-image.sh [BUILD_DIR] [IMAGE]   (defaults: build, arl:latest)
#   BASE=debian:bookworm-slim deploy/docker/build-image.sh   uses a registry's base instead.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
SRC=$(cd "$HERE/../.." && pwd)
BUILD=${1:-$SRC/build}
IMAGE=${2:-arl:latest}
BASE=${BASE:-arl-base:bookworm}
start=$(date +%s)
if [ "$BASE" = arl-base:bookworm ]; then "$HERE/make-base-image.sh" "$BASE"; fi
roles=(arl arl-reward arl-policy arl-sim-worker arl-expert)
for r in "${roles[@]}"; do
  [ -x "$BUILD/bin/$r" ] || { echo "build-image: $BUILD/bin/$r missing: build first" >&2; exit 1; }
done
CTX=$(mktemp -d "${TMPDIR:-/tmp}/arl-image.XXXXXX")
trap 'rm -rf "$CTX"' EXIT
mkdir -p "$CTX/bin"
# Stripped: the image carries no symbols (a quarter of the size of a Release build).
for r in "${roles[@]}"; do strip -o "$CTX/bin/$r" "$BUILD/bin/$r"; done
cp -r "$SRC/configs" "$CTX/configs"
cp "$SRC/deploy/fastdds-profiles.xml" "$HERE/arl-healthcheck" "$HERE/Dockerfile" "$CTX/"
docker build -q --build-arg BASE="$BASE" -t "$IMAGE" "$CTX" > "$CTX/build.log" 2>&1 ||
  { cat "$CTX/build.log" >&2; echo "build-image: docker build failed" >&2; exit 1; }
echo "build-image: $IMAGE from $BASE in $(( $(date +%s) - start )) s," \
  "$(docker image inspect -f '{{.Size}}' "$IMAGE" | awk '{printf "%.0f MB", $1/1e6}')"
