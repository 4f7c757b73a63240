#!/usr/bin/env bash
# The hardware bridge's added latency per rollout: starts arl-sim-robot on a free loopback port,
# then hw_bridge_latency runs the same five-link rollouts in process and through the bridge (it
# fails if an outcome differs).
# Usage: bench/hw_bridge_latency.sh BUILD_DIR [ROLLOUTS=100]
source "$(dirname "$0")/lib.sh" "${1:-build}"
rollouts=${2:-100}
port_file=$WORK/port
background robot "$BIN/arl-sim-robot" --port 0 --port-file "$port_file"
for _ in $(seq 100); do [ -s "$port_file" ] && break; sleep 0.05; done
[ -s "$port_file" ] || bench_fail "arl-sim-robot wrote no port to $port_file (log: ${_bench_logs[-1]})"
ignored=()
timed ignored bridge "$BIN/hw_bridge_latency" "$(cat "$port_file")" "$rollouts"
grep 'added .* ms per rollout (outcomes identical)' "$LAST_LOG" ||
  bench_fail "hw_bridge_latency printed no latency (log: $LAST_LOG)"
