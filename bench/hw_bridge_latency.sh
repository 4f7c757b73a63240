#!/usr/bin/env bash
# Starts arl-sim-robot on a free loopback port and measures the bridge's added latency.
#   bench/hw_bridge_latency.sh BUILD_BIN_DIR [rollouts]
set -euo pipefail
BIN=$1
PORT_FILE=$(mktemp)
"$BIN/arl-sim-robot" --port 0 --port-file "$PORT_FILE" 2> /dev/null &
ROBOT=$!
trap 'kill $ROBOT 2>/dev/null || true; rm -f "$PORT_FILE"' EXIT
for _ in $(seq 100); do [ -s "$PORT_FILE" ] && break; sleep 0.05; done
"$BIN/hw_bridge_latency" "$(cat "$PORT_FILE")" "${2:-100}"
