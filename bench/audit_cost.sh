#!/usr/bin/env bash
# What the dispatcher's audit (issue 11: re-executing a worker's first results and a random
# share of later ones in arl-policy) costs: the five-link PI experiment over DDS with 2 workers,
# arl-policy with the default audit (probation 2, 10 %) against none (--probation 0
# --audit-fraction 0) and against every result (--audit-fraction 1), interleaved, N runs each.
# Prints arl-policy's wall time per run and the medians.
# Usage: bench/audit_cost.sh BIN_DIR [RUNS]
set -euo pipefail
BIN=$1
RUNS=${2:-3}
SRC=$(cd "$(dirname "$0")/.." && pwd)
CFG="$SRC/configs/five_link_pi.txtpb"
WORK=$(mktemp -d "${TMPDIR:-/tmp}/arl-audit.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
DOMAIN=$(( (RANDOM % 200) + 20 ))
one() {  # one NAME AUDIT_ARGS...: prints arl-policy's wall seconds and audited results
  local name=$1; shift
  local e="audit-$name-$RANDOM"
  local pids=()
  "$BIN/arl-reward" --domain $DOMAIN --experiment $e "$CFG" > "$WORK/r.log" 2>&1 & pids+=($!)
  "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $e "$CFG" > "$WORK/e.log" 2>&1 & pids+=($!)
  for w in 1 2; do
    "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $e-w$w --experiment $e > "$WORK/w$w.log" 2>&1 &
    pids+=($!)
  done
  "$BIN/arl-policy" --domain $DOMAIN --experiment $e "$CFG" --min-workers 2 --no-progress \
    --no-store "$@" > "$WORK/p.log" 2>&1
  kill -TERM "${pids[@]}" 2>/dev/null || true
  wait "${pids[@]}" 2>/dev/null || true
  sed -n 's/.*, \([0-9.]*\) s (start-up.*/\1/p' "$WORK/p.log"
}
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
: > "$WORK/default"; : > "$WORK/none"; : > "$WORK/all"
for i in $(seq "$RUNS"); do
  one default >> "$WORK/default"
  one none --probation 0 --audit-fraction 0 >> "$WORK/none"
  one all --audit-fraction 1 >> "$WORK/all"
done
for k in none default all; do
  echo "$k: $(tr '\n' ' ' < "$WORK/$k")median $(median < "$WORK/$k") s"
done
