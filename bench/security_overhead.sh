#!/usr/bin/env bash
# What DDS Security costs (issue 11), in one run on this machine: `arl run` and
# `arl run --security PKI` of the same config (default: five-link PI, one seed), interleaved, each
# in a fresh directory, with identical results required in every pair; and the dispatch cost per
# rollout with and without security (dds_dispatch_bench). The secure runs use one PKI made
# beforehand (--security), so openssl's start-up is timed separately.
# Usage: bench/security_overhead.sh [BUILD_DIR] [CONFIG] [REPEATS] [ROUNDS]
source "$(dirname "$0")/lib.sh" "${1:-build}"
cfg=${2:-$SRC/configs/five_link_pi.txtpb}
repeats=${3:-5}
rounds=${4:-500}
domain=$(( (RANDOM % 100) + 120 ))
pki_s=()
timed pki_s make-pki "$BIN/arl-make-pki" "$WORK/pki" reward policy worker-1 expert-programmed
plain=() secure=() plain_x=() secure_x=()
declare -A parts=()  # parts[MODE-PART]: space-separated seconds of arl-policy's split, per run
# split MODE: arl-policy's start-up / rollouts / rewards split of the run just timed.
split() {
  local line part x
  line=$(grep -o '(start-up [^)]*)' "$LAST_LOG" || true)
  [ -n "$line" ] || bench_fail "arl run printed no start-up/rollouts/rewards split ($LAST_LOG)"
  for part in start-up rollouts rewards; do
    x=$(number "$1 $part" "$(sed -n "s/.*$part \([0-9.e+-]*\) s.*/\1/p" <<< "$line")")
    parts[$1-$part]+="$x "
  done
}
for i in $(seq "$repeats"); do
  p=$(fresh plain)
  timed plain plain "$BIN/arl" run "$cfg" "${SETS[@]}" --out "$p" --no-progress --domain "$domain"
  split plain
  x=$(wall_seconds "$p")
  plain_x+=("$x")
  s=$(fresh secure)
  timed secure secure "$BIN/arl" run "$cfg" "${SETS[@]}" --out "$s" --no-progress \
    --domain "$domain" --security "$WORK/pki"
  split secure
  x=$(wall_seconds "$s")
  secure_x+=("$x")
  same_results "$p" "$s"
done
a=$(median "${plain[@]}")
b=$(median "${secure[@]}")
ax=$(median "${plain_x[@]}")
bx=$(median "${secure_x[@]}")
r=$(ratio "$b" "$a")
rx=$(ratio "$bx" "$ax")
checked dispatch-plain "$BIN/dds_dispatch_bench" "$rounds"
dp=$(tail -n 1 "$LAST_LOG")
checked dispatch-secure "$BIN/dds_dispatch_bench" "$rounds" "$WORK/pki"
ds=$(tail -n 1 "$LAST_LOG")
echo "config $cfg, median of $repeats interleaved pairs (results identical in every pair)"
echo "samples, whole arl run (s): plain  ${plain[*]}"
echo "                            secure ${secure[*]}"
echo "samples, experiment wall_seconds: plain ${plain_x[*]}"
echo "                                  secure ${secure_x[*]}"
echo "arl run:          $a s   arl run --security: $b s   ratio $r"
echo "wall_seconds:     $ax s   secure: $bx s   ratio $rx"
for part in start-up rollouts rewards; do
  # shellcheck disable=SC2086 # the lists are space-separated numbers
  mp=$(median ${parts[plain-$part]})
  # shellcheck disable=SC2086
  ms=$(median ${parts[secure-$part]})
  echo "arl-policy $part (median): plain $mp s, secure $ms s"
done
echo "make-pki (4 identities): ${pki_s[0]} s"
echo "dispatch, plain:  $dp"
echo "dispatch, secure: $ds"
