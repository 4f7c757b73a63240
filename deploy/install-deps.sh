#!/usr/bin/env bash
# Installs every build and run-time dependency of ARL from Debian 12's own packages.
# Idempotent; run as root (or with sudo available). Nothing is downloaded from outside Debian.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libfastrtps-dev fastddsgen fastdds-tools   # Fast DDS 2.9.1, IDL code generator, CLI
  cyclonedds-dev cyclonedds-tools             # a second DDS implementation: the Cyclone DDS client test
  libeigen3-dev                              # linear algebra
  libode-dev                                 # rigid-body simulation
  libnlopt-cxx-dev                           # L-BFGS for GP hyperparameters and the REPS dual
  libprotobuf-dev protobuf-compiler          # stored records and configs
  libgtest-dev libbenchmark-dev              # tests and micro-benchmarks
  libcli11-dev                               # command-line parsing
  libsqlite3-dev                             # the experiment store
  clang libclang-rt-14-dev                   # libFuzzer targets (fuzz/run.sh)
  nlohmann-json3-dev                         # summary.json
  clang-format
  bc python3 python3-venv                    # benchmark scripts (run_gp_compare.sh makes a venv)
  docker.io docker-compose debootstrap       # images and the compose tests (deploy/docker/)
  iproute2 tcpdump nftables                  # network-namespace tests (tests/netns/)
  libcpp-httplib-dev                         # arl-expert web: HTTP server, Server-Sent Events
  libssl-dev openssl                         # DDS Security: --security checks, make-pki.sh
  chromium chromium-driver python3-selenium curl  # the rating page's tests (a real browser)
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
echo "install-deps: all ${#packages[@]} packages present"

# The compose tests need a running Docker daemon (nothing is pulled: images are made locally).
if ! docker info > /dev/null 2>&1; then
  $SUDO service docker start > /dev/null 2>&1 || true
  for _ in $(seq 30); do docker info > /dev/null 2>&1 && break; sleep 1; done
  docker info > /dev/null 2>&1 || echo "install-deps: warning: the Docker daemon is not running" >&2
fi
