#!/usr/bin/env bash
# What the dispatcher's audit (issue 11: re-executing a worker's first results and a random
# share of later ones in arl-policy) costs: the five-link PI experiment over DDS with 2 workers,
# arl-policy with the default audit (probation 2, 10 %) against none (--probation 0
# --audit-fraction 0) and against every result (--audit-fraction 1), interleaved, N runs each,
# every run in a fresh directory and with the first run's results. Prints arl-policy's wall time
# per run and the medians.
# Usage: bench/audit_cost.sh BUILD_DIR [RUNS]
source "$(dirname "$0")/lib.sh" "${1:-build}"
runs=${2:-3}
cfg=$SRC/configs/five_link_pi.txtpb
domain=$(( (RANDOM % 100) + 120 ))
default=() none=() all=() ignored=()
one() {  # one ARRAY AUDIT_ARGS...: one experiment; appends arl-policy's wall seconds to ARRAY
  local name=$1 e="audit-$1-$RANDOM" d w x
  shift
  d=$(fresh "$name")
  background reward "$BIN/arl-reward" --domain "$domain" --experiment "$e" "$cfg" "${SETS[@]}"
  background expert "$BIN/arl-expert" programmed --domain "$domain" --experiment "$e" "$cfg" \
    "${SETS[@]}"
  for w in 1 2; do
    background "worker-$w" "$BIN/arl-sim-worker" --domain "$domain" --worker-id "$e-w$w" \
      --experiment "$e"
  done
  timed ignored "policy-$name" "$BIN/arl-policy" --domain "$domain" --experiment "$e" "$cfg" \
    "${SETS[@]}" --min-workers 2 --no-progress --no-store --out "$d" "$@"
  stop_background
  x=$(wall_seconds "$d")
  local -n into=$name
  into+=("$x")
  if [ -n "${first:-}" ]; then same_results "$first" "$d"; else first=$d; fi
}
for i in $(seq "$runs"); do
  one default
  one none --probation 0 --audit-fraction 0
  one all --audit-fraction 1
done
row() {  # row ARRAY
  local -n samples=$1
  local m
  m=$(median "${samples[@]}")
  echo "$1: ${samples[*]} median $m s"
}
for k in none default all; do row "$k"; done
echo "(results identical in every run)"
