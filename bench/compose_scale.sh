#!/usr/bin/env bash
# Does `--scale worker=N` finish sooner than one worker? (issue 10). Runs the compose experiment of
# tests/compose/scale.sh (five-link PI, 200 rollouts, 0.2 ms ODE steps: enough work per rollout for
# workers to matter) with 1 and with N workers, PAIRS times, alternating which goes first, and
# prints every wall time (the policy's `wall_seconds`), the medians, their ratio and the median of
# the per-pair ratios, with the load average. Every run's summary must equal the first one's.
# Usage: bench/compose_scale.sh BUILD_DIR [PAIRS=5] [N=4]   (needs the arl:latest image:
#        `ctest --test-dir BUILD_DIR -R compose.image` builds it)
set -euo pipefail
build=$(cd "${1:?usage: bench/compose_scale.sh BUILD_DIR [PAIRS] [N]}" && pwd)
pairs=${2:-5}
n=${3:-4}
src=$(cd "$(dirname "$0")/.." && pwd)
source "$src/tests/compose/compose_lib.sh" "$build/bin" "$src"
export ARL_SET='total_rollouts: 200 task { five_link { time_step: 0.0002 } }'
run() {  # run WORKERS DEST: one experiment, its summary.json into DEST
  ARL_CONFIG=/opt/arl/configs/five_link_pi.txtpb ARL_MIN_WORKERS=$1 up --scale worker="$1"
  collect "$2"
  "${COMPOSE[@]}" down -v -t 2 > /dev/null 2>&1
}
wall() { json_get "$1/summary.json" "['wall_seconds']"; }
one=() many=()
for i in $(seq "$pairs"); do
  if [ $((i % 2)) = 1 ]; then order="1 $n"; else order="$n 1"; fi
  for w in $order; do
    run "$w" "$WORK/p$i-w$w"
    # Pair 1 runs one worker first: every later run must give its result.
    [ "$i-$w" = 1-1 ] || same_summary "$WORK/p1-w1/summary.json" "$WORK/p$i-w$w/summary.json"
  done
  one+=("$(wall "$WORK/p$i-w1")")
  many+=("$(wall "$WORK/p$i-w$n")")
  echo "pair $i: 1 worker ${one[-1]} s, $n workers ${many[-1]} s (load $(cut -d' ' -f1-3 /proc/loadavg))"
done
python3 - "$n" "${one[*]}" "${many[*]}" << 'EOF'
import statistics, sys
n, one, many = sys.argv[1], [float(x) for x in sys.argv[2].split()], [float(x) for x in sys.argv[3].split()]
m1, mn = statistics.median(one), statistics.median(many)
pairs = statistics.median(a / b for a, b in zip(one, many))
print(f"median wall: 1 worker {m1:.2f} s, {n} workers {mn:.2f} s; ratio of medians {m1 / mn:.2f}x, "
      f"median of pair ratios {pairs:.2f}x over {len(one)} pairs")
EOF
