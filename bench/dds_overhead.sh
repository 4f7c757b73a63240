#!/usr/bin/env bash
# Overhead of the distributed system and its speed-up, in one run on this machine:
#   arl experiment (in-process)  vs  arl run --workers 1  vs  arl run --workers 2
# on the same config (default: the five-link PI recipe, one seed). Prints wall times and ratios.
# Usage: bench/dds_overhead.sh [BUILD_DIR] [CONFIG] [REPEATS]
set -euo pipefail
build=${1:-build}
cfg=${2:-configs/five_link_pi.txtpb}
repeats=${3:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
t() { local s=$(date +%s.%N); "$@" > /dev/null 2>&1; echo "$(date +%s.%N) - $s" | bc; }
med() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
inproc=(); one=(); two=()
for i in $(seq "$repeats"); do
  inproc+=("$(t "$build/bin/arl" experiment "$cfg" --out "$out/in" --no-progress)")
  one+=("$(t "$build/bin/arl" run "$cfg" --workers 1 --out "$out/one" --no-progress --domain 61)")
  two+=("$(t "$build/bin/arl" run "$cfg" --workers 2 --out "$out/two" --no-progress --domain 62)")
done
a=$(med "${inproc[@]}"); b=$(med "${one[@]}"); c=$(med "${two[@]}")
echo "config $cfg, median of $repeats"
echo "samples (s): in-process ${inproc[*]}"
echo "             1 worker   ${one[*]}"
echo "             2 workers  ${two[*]}"
echo "arl experiment (in-process): $a s"
echo "arl run --workers 1:         $b s   ratio to in-process $(echo "scale=3; $b / $a" | bc)"
echo "arl run --workers 2:         $c s   speed-up over 1 worker $(echo "scale=3; $b / $c" | bc)"
