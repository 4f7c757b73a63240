#!/usr/bin/env bash
# The rating page's latency over 100 queries (vanilla RL on the five-link task: every rollout is
# a query): query published -> visible in the page, and submit -> RatingAck shown, as measured
# in headless Chromium; plus the page's weight and time to interactive.
# Usage: bench/web_latency.sh BUILD_BIN_DIR   (about a minute)
set -euo pipefail
BIN=${1:-build/bin}
SRC=$(cd "$(dirname "$0")/.." && pwd)
WORK=$(mktemp -d)
DOMAIN=$(( (RANDOM % 100) + 120 ))
PIDS=()
trap 'kill "${PIDS[@]}" 2>/dev/null; sleep 0.3; rm -rf "$WORK"' EXIT
CFG="$SRC/configs/five_link_vanilla.txtpb"
SET='total_rollouts: 100'
E=latency
"$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" > "$WORK/reward.log" 2>&1 & PIDS+=($!)
"$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E > "$WORK/worker.log" 2>&1 & PIDS+=($!)
"$BIN/arl-expert" web --domain $DOMAIN --experiment $E --expert-id bench --listen 127.0.0.1:0 > "$WORK/web.log" 2>&1 & PIDS+=($!)
for _ in $(seq 100); do grep -q "http://" "$WORK/web.log" 2>/dev/null && break; sleep 0.1; done
URL=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/web.log")
"$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" --out "$WORK/out" \
  --no-progress > "$WORK/policy.log" 2>&1 & PIDS+=($!)
/usr/bin/python3 "$SRC/bench/web_latency.py" "$URL" "$WORK/out/summary.json" 100
