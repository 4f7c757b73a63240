#!/usr/bin/env bash
# The held-out suite (issue 7): every variant in configs/heldout/ with the default recipe next to
# vanilla RL (the expert rates every rollout), plus the shipped via-point tasks, so that one
# recipe is judged on tasks nobody tuned it for. Five-link variants over FIVE_LINK_SEEDS seeds
# (default 10); via-point variants at ratings budgets 5 and 10 over VIA_SEEDS seeds (default 50).
# Usage: bench/heldout.sh [BUILD_DIR] [OUT_DIR] [FIVE_LINK_SEEDS] [VIA_SEEDS] [five_link|via|all]
set -euo pipefail
build=${1:-build}
out=${2:-results/heldout}
fl_seeds=${3:-10}
via_seeds=${4:-50}
which=${5:-all}
arl="$build/bin/arl"
mkdir -p "$out"
run() {  # name config seeds [--set ...]
  local name=$1 cfg=$2 seeds=$3
  shift 3
  "$arl" experiment "$cfg" --seeds "$seeds" --out "$out/$name" --no-progress "$@" > /dev/null
  echo "done $name" >&2
}
if [ "$which" != via ]; then
  for cfg in configs/heldout/five_link_*.txtpb; do
    name=$(basename "$cfg" .txtpb)
    run "$name" "$cfg" "$fl_seeds"
    run "$name.vanilla" "$cfg" "$fl_seeds" --set 'acquisition: VANILLA'
  done
fi
if [ "$which" != five_link ]; then
  # The shipped via-point tasks (Table II) and the held-out ones.
  for spec in "via1_shipped:configs/via1_budget5.txtpb" "via2_shipped:configs/via2_budget5.txtpb" \
              $(for c in configs/heldout/via*.txtpb; do echo "$(basename "$c" .txtpb):$c"; done); do
    name=${spec%%:*}
    cfg=${spec#*:}
    for b in 5 10; do run "$name.b$b" "$cfg" "$via_seeds" --set "query { budget: $b }"; done
    run "$name.vanilla" "$cfg" "$via_seeds" --set 'acquisition: VANILLA'
  done
fi
python3 bench/heldout_table.py "$out" | tee "$out/table.md"
