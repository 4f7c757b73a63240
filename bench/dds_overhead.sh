#!/usr/bin/env bash
# Overhead of the distributed system and its speed-up, in one run on this machine:
#   arl experiment (in-process)  vs  arl run --workers 1  vs  arl run --workers 2
# on the same config (default: the five-link PI recipe, one seed), interleaved, each run in a
# fresh directory. Every run's results must equal the in-process run's (summary and CSVs).
# Prints wall times (of the whole command) and the ratios of the medians.
# Usage: bench/dds_overhead.sh [BUILD_DIR] [CONFIG] [REPEATS]
source "$(dirname "$0")/lib.sh" "${1:-build}"
cfg=${2:-$SRC/configs/five_link_pi.txtpb}
repeats=${3:-3}
domain=$(( (RANDOM % 100) + 120 ))
inproc=() one=() two=()
for i in $(seq "$repeats"); do
  d=$(fresh in)
  timed inproc in-process "$BIN/arl" experiment "$cfg" "${SETS[@]}" --out "$d" --no-progress
  if [ "$i" = 1 ]; then first=$d; else same_results "$first" "$d"; fi
  d=$(fresh one)
  timed one workers-1 "$BIN/arl" run "$cfg" "${SETS[@]}" --workers 1 --out "$d" --no-progress \
    --domain "$domain"
  same_results "$first" "$d"
  d=$(fresh two)
  timed two workers-2 "$BIN/arl" run "$cfg" "${SETS[@]}" --workers 2 --out "$d" --no-progress \
    --domain "$domain"
  same_results "$first" "$d"
done
a=$(median "${inproc[@]}")
b=$(median "${one[@]}")
c=$(median "${two[@]}")
r1=$(ratio "$b" "$a")
r2=$(ratio "$b" "$c")
echo "config $cfg, median of $repeats interleaved runs (results identical in every run)"
echo "samples (s): in-process ${inproc[*]}"
echo "             1 worker   ${one[*]}"
echo "             2 workers  ${two[*]}"
echo "arl experiment (in-process): $a s"
echo "arl run --workers 1:         $b s   ratio to in-process $r1"
echo "arl run --workers 2:         $c s   speed-up over 1 worker $r2"
