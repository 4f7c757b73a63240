#!/usr/bin/env bash
# Issue 21, item 7: many experiments at once on one domain, sharing one pool of rollout workers.
# EXPERIMENTS `arl run --workers 0` (each with its own reward service, policy service and
# programmed expert, and a seed of its own) start together against WORKERS arl-sim-workers that
# serve any experiment. Each result must equal its in-process run (summary.json and the CSVs):
# the workers interleave the experiments' episodes, and seeding per episode makes that invisible.
# Reports the wall time against the in-process runs one after the other, and each worker's share
# of the rollouts and its CPU utilisation (CPU seconds / wall seconds).
#
# Usage: bench/shared_workers.sh BUILD_DIR [EXPERIMENTS] [WORKERS] [CONFIG]
source "$(dirname "$0")/lib.sh" "$1"
N=${2:-8}
W=${3:-4}
CONFIG=${4:-$SRC/configs/via1_budget10.txtpb}
DOMAIN=$(( 40 + RANDOM % 150 ))
seq_times=()
for k in $(seq 1 "$N"); do
  timed seq_times "inproc-$k" "$BIN/arl" experiment "$CONFIG" "${SETS[@]}" --set "seed: $k" \
    --out "$WORK/inproc-$k" --no-progress
done
worker_pids=()
for w in $(seq 1 "$W"); do
  background "worker-$w" "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id "pool-w$w"
  worker_pids+=("$LAST_PID")
done
cpu_of() { awk -v hz="$(getconf CLK_TCK)" '{printf "%.2f", ($14 + $15) / hz}' "/proc/$1/stat"; }
cpu0=(); for p in "${worker_pids[@]}"; do cpu0+=("$(cpu_of "$p")"); done
t0=$(date +%s.%N)
runs=()
for k in $(seq 1 "$N"); do
  _bench_log "run-$k"
  (trap - EXIT; exec timeout --kill-after=10 "$BENCH_TIMEOUT" "$BIN/arl" run "$CONFIG" \
    "${SETS[@]}" --set "seed: $k" --domain $DOMAIN --experiment "shared-$k" --workers 0 \
    --out "$WORK/run-$k" --no-progress) > "$LOG" 2>&1 &
  runs+=("$!:$LOG")
done
for r in "${runs[@]}"; do
  rc=0; wait "${r%%:*}" || rc=$?
  [ "$rc" = 0 ] || _bench_command_failed "$rc" "${r#*:}" arl run "(one of the $N)"
done
t1=$(date +%s.%N)
wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
for k in $(seq 1 "$N"); do same_results "$WORK/inproc-$k" "$WORK/run-$k"; done
seq_total=$(printf '%s\n' "${seq_times[@]}" | awk '{ s += $1 } END { printf "%.1f", s }')
util=()
for i in "${!worker_pids[@]}"; do
  c=$(cpu_of "${worker_pids[$i]}")
  util+=("$(awk -v a="${cpu0[$i]}" -v b="$c" -v w="$wall" 'BEGIN { printf "%.2f", (b - a) / w }')")
done
stop_background
rollouts=()
for w in $(seq 1 "$W"); do
  n=$(sed -n 's/.*executed \([0-9]*\) rollouts.*/\1/p' "$WORK"/logs/*-worker-$w.log | tail -1)
  rollouts+=("$(number "rollouts of worker $w" "${n:-x}")")
done
echo "shared_workers: $N experiments on $W shared workers: all $N results equal their in-process runs"
echo "shared_workers: wall ${wall} s at once, against ${seq_total} s for the $N in-process runs one after the other (ratio $(ratio "$wall" "$seq_total"))"
echo "shared_workers: rollouts per worker ${rollouts[*]}; CPU utilisation per worker ${util[*]} (CPU s / wall s)"
