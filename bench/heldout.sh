#!/usr/bin/env bash
# The held-out suite (issue 7): every variant in configs/heldout/ with the default recipe next to
# vanilla RL (the expert rates every rollout), plus the shipped via-point tasks, so that one
# recipe is judged on tasks nobody tuned it for. Five-link variants over FIVE_LINK_SEEDS seeds
# (default 10); via-point variants at ratings budgets 5 and 10 over VIA_SEEDS seeds (default 50);
# the throwing task (issue 16: shipped, contextual and configs/heldout/throw_*) over
# FIVE_LINK_SEEDS seeds.
# OUT_DIR must not exist yet (default: results/heldout-DATE-TIME), so no result of an earlier run
# is ever read back; every experiment it runs must succeed and every row of the table be present.
# Usage: bench/heldout.sh [BUILD_DIR] [OUT_DIR] [FIVE_LINK_SEEDS] [VIA_SEEDS] [five_link|via|throw|all]
source "$(dirname "$0")/lib.sh" "${1:-build}"
out=${2:-results/heldout-$(date +%Y%m%d-%H%M%S)}
fl_seeds=${3:-10}
via_seeds=${4:-50}
which=${5:-all}
[ ! -e "$out" ] || bench_fail "$out exists: give a new OUT_DIR (results of an earlier run are never mixed in)"
mkdir -p "$out"
run() {  # run NAME CONFIG SEEDS [--set ...]
  local name=$1 cfg=$2 seeds=$3
  shift 3
  checked "$name" "$BIN/arl" experiment "$cfg" --seeds "$seeds" --out "$out/$name" --no-progress \
    "${SETS[@]}" "$@"
  expect_file "$out/$name/summary.json"
  echo "done $name" >&2
}
if [ "$which" = all ] || [ "$which" = five_link ]; then
  for cfg in "$SRC"/configs/heldout/five_link_*.txtpb; do
    name=$(basename "$cfg" .txtpb)
    run "$name" "$cfg" "$fl_seeds"
    run "$name.vanilla" "$cfg" "$fl_seeds" --set 'acquisition: VANILLA'
  done
fi
if [ "$which" = all ] || [ "$which" = throw ]; then
  for spec in "throw_shipped:$SRC/configs/throw_pi.txtpb" "throw_contextual:$SRC/configs/throw_contextual.txtpb" \
              $(for c in "$SRC"/configs/heldout/throw_*.txtpb; do echo "$(basename "$c" .txtpb):$c"; done); do
    name=${spec%%:*}
    cfg=${spec#*:}
    run "$name" "$cfg" "$fl_seeds"
    run "$name.vanilla" "$cfg" "$fl_seeds" --set 'acquisition: VANILLA'
  done
fi
if [ "$which" = all ] || [ "$which" = via ]; then
  # The shipped via-point tasks (Table II) and the held-out ones.
  for spec in "via1_shipped:$SRC/configs/via1_budget5.txtpb" "via2_shipped:$SRC/configs/via2_budget5.txtpb" \
              $(for c in "$SRC"/configs/heldout/via*.txtpb; do echo "$(basename "$c" .txtpb):$c"; done); do
    name=${spec%%:*}
    cfg=${spec#*:}
    for b in 5 10; do run "$name.b$b" "$cfg" "$via_seeds" --set "query { budget: $b }"; done
    run "$name.vanilla" "$cfg" "$via_seeds" --set 'acquisition: VANILLA'
  done
fi
checked table python3 "$SRC/bench/heldout_table.py" "$out"
tee "$out/table.md" < "$LAST_LOG"
