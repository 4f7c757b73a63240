#!/usr/bin/env bash
# The cost of durability: `arl run` of the five-link PI experiment with the experiment store
# against without (--no-store), interleaved, N runs each; prints each wall time, the medians and
# their ratio. Usage: bench/store_cost.sh BUILD_BIN_DIR [N=5] [WORKERS=2]
set -euo pipefail
BIN=$1; N=${2:-5}; W=${3:-2}
SRC=$(cd "$(dirname "$0")/.." && pwd)
WORK=$(mktemp -d); trap 'rm -rf "$WORK"' EXIT
with=() without=()
wall() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['wall_seconds'])" "$1"; }
for i in $(seq 1 "$N"); do
  "$BIN/arl" run "$SRC/configs/five_link_pi.txtpb" --workers "$W" --domain 91 --no-progress \
    --out "$WORK/with-$i" > /dev/null 2>&1
  with+=("$(wall "$WORK/with-$i/summary.json")")
  "$BIN/arl" run "$SRC/configs/five_link_pi.txtpb" --workers "$W" --domain 91 --no-progress \
    --no-store --out "$WORK/without-$i" > /dev/null 2>&1
  without+=("$(wall "$WORK/without-$i/summary.json")")
  cmp <(grep -v wall_seconds "$WORK/with-$i/summary.json") \
      <(grep -v wall_seconds "$WORK/without-$i/summary.json") > /dev/null
done
python3 - "${with[*]}" "${without[*]}" <<'PY'
import statistics, sys
w = [float(x) for x in sys.argv[1].split()]
o = [float(x) for x in sys.argv[2].split()]
print("with store   :", " ".join(f"{x:.2f}" for x in w), f"median {statistics.median(w):.2f} s")
print("without store:", " ".join(f"{x:.2f}" for x in o), f"median {statistics.median(o):.2f} s")
print(f"ratio of medians: {statistics.median(w) / statistics.median(o):.3f}")
PY
