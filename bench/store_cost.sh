#!/usr/bin/env bash
# The cost of durability: `arl run` of the five-link PI experiment with the experiment store
# against without (--no-store), interleaved, N runs each, each in a fresh directory; the two must
# give the same results. Prints each run's wall_seconds, the medians and their ratio.
# Usage: bench/store_cost.sh BUILD_DIR [N=5] [WORKERS=2]
source "$(dirname "$0")/lib.sh" "${1:-build}"
n=${2:-5}
w=${3:-2}
cfg=$SRC/configs/five_link_pi.txtpb
domain=$(( (RANDOM % 100) + 120 ))
with=() without=() ignored=()
for i in $(seq "$n"); do
  a=$(fresh with)
  timed ignored with-store "$BIN/arl" run "$cfg" "${SETS[@]}" --workers "$w" --domain "$domain" \
    --no-progress --out "$a"
  expect_file "$a/store/experiment.sqlite"
  x=$(wall_seconds "$a")
  with+=("$x")
  b=$(fresh without)
  timed ignored no-store "$BIN/arl" run "$cfg" "${SETS[@]}" --workers "$w" --domain "$domain" \
    --no-progress --no-store --out "$b"
  [ ! -e "$b/store/experiment.sqlite" ] || bench_fail "--no-store wrote a store in $b"
  x=$(wall_seconds "$b")
  without+=("$x")
  same_results "$a" "$b"
done
mw=$(median "${with[@]}")
mo=$(median "${without[@]}")
r=$(ratio "$mw" "$mo")
echo "with store   : ${with[*]}  median $mw s"
echo "without store: ${without[*]}  median $mo s"
echo "ratio of medians: $r (results identical in every pair)"
