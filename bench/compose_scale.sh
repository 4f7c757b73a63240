#!/usr/bin/env bash
# Does `--scale worker=N` finish sooner than one worker? (issue 10). Runs the compose experiment of
# tests/compose/scale.sh (five-link PI, 200 rollouts, 0.2 ms ODE steps: enough work per rollout for
# workers to matter) with 1 and with N workers, PAIRS times, alternating which goes first, and
# prints every wall time (the policy's `wall_seconds`), the medians, their ratio and the median of
# the per-pair ratios, with the load average. Every run's summary must equal the first one's; a
# policy that fails or does not finish stops the bench with the containers' last log lines.
# Usage: bench/compose_scale.sh BUILD_DIR [PAIRS=5] [N=4]   (needs the arl:latest image:
#        `ctest --test-dir BUILD_DIR -R compose.image` builds it)
build=$(cd "${1:?usage: bench/compose_scale.sh BUILD_DIR [PAIRS] [N]}" && pwd)
pairs=${2:-5}
n=${3:-4}
src=$(cd "$(dirname "$0")/.." && pwd)
source "$src/tests/compose/compose_lib.sh" "$build/bin" "$src"
source "$src/bench/lib.sh" "$build"
# ARL_BENCH_SET (bench_smoke's tiny setting) replaces the bench's own: compose passes one --set.
export ARL_SET=${ARL_BENCH_SET:-"total_rollouts: 200 task { five_link { time_step: 0.0002 } }"}
run() {  # run WORKERS DEST: one experiment, its summary.json into DEST
  ARL_CONFIG=/opt/arl/configs/five_link_pi.txtpb ARL_MIN_WORKERS=$1 up --scale worker="$1"
  collect "$2"
  "${COMPOSE[@]}" down -v -t 2 > /dev/null 2>&1
}
one=() many=()
for i in $(seq "$pairs"); do
  if [ $((i % 2)) = 1 ]; then order="1 $n"; else order="$n 1"; fi
  for w in $order; do
    run "$w" "$WORK/p$i-w$w"
    # Pair 1 runs one worker first: every later run must give its result.
    [ "$i-$w" = 1-1 ] || same_results "$WORK/p1-w1" "$WORK/p$i-w$w"
  done
  x=$(wall_seconds "$WORK/p$i-w1")
  one+=("$x")
  x=$(wall_seconds "$WORK/p$i-w$n")
  many+=("$x")
  echo "pair $i: 1 worker ${one[-1]} s, $n workers ${many[-1]} s (load $(cut -d' ' -f1-3 /proc/loadavg))"
done
pair_ratios=()
for i in "${!one[@]}"; do
  x=$(ratio "${one[$i]}" "${many[$i]}")
  pair_ratios+=("$x")
done
m1=$(median "${one[@]}")
mn=$(median "${many[@]}")
r=$(ratio "$m1" "$mn")
rp=$(median "${pair_ratios[@]}")
echo "median wall: 1 worker $m1 s, $n workers $mn s; ratio of medians ${r}x, median of pair" \
  "ratios ${rp}x over $pairs pairs (summaries identical)"
