#!/usr/bin/env bash
# Makes ARL's base image locally, without a registry: a Debian 12 minbase root filesystem made by
# debootstrap with the run-time libraries of the ARL executables, imported with `docker import`.
# Cached: does nothing if the image already exists (pass --force to remake it).
# Usage: deploy/docker/make-base-image.sh [--force] [IMAGE]   (default IMAGE: arl-base:bookworm)
# Needs root (debootstrap) and a Debian mirror (ARL_DEBIAN_MIRROR, default deb.debian.org).
set -euo pipefail
force=0
if [ "${1:-}" = "--force" ]; then force=1; shift; fi
IMAGE=${1:-arl-base:bookworm}
MIRROR=${ARL_DEBIAN_MIRROR:-http://deb.debian.org/debian}

if [ "$force" = 0 ] && docker image inspect "$IMAGE" > /dev/null 2>&1; then
  echo "make-base-image: $IMAGE exists (cached)"
  exit 0
fi

# What the executables link (ldd of build/bin/*) plus the Discovery Server (fastdds-tools).
# libfastrtps2.9 brings libfastcdr1, libfoonathan-memory, libtinyxml2 and libssl3.
include=libfastrtps2.9,libode8,libnlopt-cxx0,libprotobuf32,libsqlite3-0,libcpp-httplib0.11,fastdds-tools,ca-certificates

ROOTFS=$(mktemp -d "${TMPDIR:-/tmp}/arl-rootfs.XXXXXX")
trap 'rm -rf "$ROOTFS"' EXIT
start=$(date +%s)
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO debootstrap --variant=minbase --include="$include" bookworm "$ROOTFS" "$MIRROR" \
  > "$ROOTFS.log" 2>&1 || { tail -n 30 "$ROOTFS.log"; echo "make-base-image: debootstrap failed" >&2; exit 1; }
# An image needs no package cache, documentation or lists; they would only add size.
$SUDO rm -rf "$ROOTFS"/var/cache/apt/archives/*.deb "$ROOTFS"/var/lib/apt/lists/* \
  "$ROOTFS"/usr/share/doc/* "$ROOTFS"/usr/share/man/* "$ROOTFS"/usr/share/locale/*
$SUDO tar -C "$ROOTFS" -c . | docker import \
  --change 'ENV LANG=C.UTF-8' --change 'CMD ["/bin/bash"]' - "$IMAGE" > /dev/null
rm -f "$ROOTFS.log"
echo "make-base-image: $IMAGE made in $(( $(date +%s) - start )) s," \
  "$(docker image inspect -f '{{.Size}}' "$IMAGE" | awk '{printf "%.0f MB", $1/1e6}')"
