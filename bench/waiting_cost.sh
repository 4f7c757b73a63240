#!/usr/bin/env bash
# Issue 21, item 3: what a waiting experiment costs. `arl run --expert none` reaches its first
# query and waits for a rating nobody gives; after SETTLE seconds the CPU time of each service
# (the idle worker included) is read from /proc for SECONDS more, and reported as a share of one
# core. The floor is 1 % for each; the script exits 1 above it. The waiting policy service's
# repeated log lines are counted too.
#
# Usage: bench/waiting_cost.sh BUILD_DIR [SECONDS] [SETTLE]
source "$(dirname "$0")/lib.sh" "$1"
SECONDS_=${2:-120}
SETTLE=${3:-10}
CONFIG=$SRC/configs/via1_budget10.txtpb
DOMAIN=$(( 40 + RANDOM % 150 ))
background run "$BIN/arl" run "$CONFIG" "${SETS[@]}" --domain $DOMAIN --experiment waiting \
  --workers 1 --expert none --out "$WORK/run" --no-progress
run_log=$LOG
run_pid=$LAST_PID
deadline=$(( $(date +%s) + 60 ))
until "$BIN/arl" status --domain $DOMAIN --wait 1 2> /dev/null | grep -q "waiting for: a query pending"; do
  [ "$(date +%s)" -lt "$deadline" ] || bench_fail "the run never waited for a rating"
  kill -0 "$run_pid" 2> /dev/null || bench_fail "arl run ended"
done
sleep "$SETTLE"
cpu_of() { awk -v hz="$(getconf CLK_TCK)" '{printf "%.3f", ($14 + $15) / hz}' "/proc/$1/stat"; }
declare -A pid0 cpu0
for name in arl-policy arl-reward arl-sim-worker; do
  pid0[$name]=$(pgrep -P "$run_pid" -f "$name" | head -1)
  [ -n "${pid0[$name]}" ] || bench_fail "no $name child of arl run"
  cpu0[$name]=$(cpu_of "${pid0[$name]}")
done
lines0=$(wc -l < "$run_log")
sleep "$SECONDS_"
over=0
for name in arl-policy arl-reward arl-sim-worker; do
  c=$(cpu_of "${pid0[$name]}")
  share=$(awk -v a="${cpu0[$name]}" -v b="$c" -v s="$SECONDS_" 'BEGIN { printf "%.2f", 100 * (b - a) / s }')
  echo "waiting_cost: $name $share % of a core while waiting ($(awk -v a="${cpu0[$name]}" -v b="$c" 'BEGIN { printf "%.2f", b - a }') CPU s in $SECONDS_ s)"
  awk -v s="$share" 'BEGIN { exit !(s > 1.0) }' && over=1
done
echo "waiting_cost: $(( $(wc -l < "$run_log") - lines0 )) log lines in $SECONDS_ s of waiting"
[ "$over" = 0 ] || bench_fail "a waiting service costs more than 1 % of a core"
