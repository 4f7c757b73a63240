#!/usr/bin/env bash
# The rating page's latency over Q queries (vanilla RL on the five-link task: every rollout is
# a query): query published -> visible in the page, and submit -> RatingAck shown, as measured
# in headless Chromium; plus the page's weight and time to interactive. Fails if the page saw
# fewer queries than the experiment asked, or if a service or the experiment failed.
# Usage: bench/web_latency.sh BUILD_DIR [QUERIES=100]   (about a minute at 100)
source "$(dirname "$0")/lib.sh" "${1:-build}"
queries=${2:-100}
cfg=$SRC/configs/five_link_vanilla.txtpb
per_iteration=$(( queries < 20 ? queries : 20 ))
set_=(--set "total_rollouts: $queries policy_search { rollouts_per_iteration: $per_iteration }")
domain=$(( (RANDOM % 100) + 120 ))
e=latency-$RANDOM
background reward "$BIN/arl-reward" --domain "$domain" --experiment "$e" "$cfg" "${set_[@]}"
background worker "$BIN/arl-sim-worker" --domain "$domain" --worker-id "$e-w1" --experiment "$e"
background web "$BIN/arl-expert" web --domain "$domain" --experiment "$e" --expert-id bench \
  --listen 127.0.0.1:0
web_log=${_bench_logs[-1]}
for _ in $(seq 100); do grep -q "http://" "$web_log" 2> /dev/null && break; sleep 0.1; done
url=$(grep -o 'http://127.0.0.1:[0-9]*/' "$web_log" || true)
[ -n "$url" ] || { tail -n 20 "$web_log" >&2; bench_fail "the rating page did not say its address"; }
background policy "$BIN/arl-policy" --domain "$domain" --experiment "$e" "$cfg" "${set_[@]}" \
  --out "$WORK/out" --no-progress
ignored=()
timed ignored browser /usr/bin/python3 "$SRC/bench/web_latency.py" "$url" "$WORK/out/summary.json" \
  "$queries" "$LAST_PID"
cat "$LAST_LOG"
