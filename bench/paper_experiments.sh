#!/usr/bin/env bash
# Reproduces the paper's simulated evaluation (§IV-A, Fig. 4-6, Table II) with the shipped
# configs: every config in configs/ over SEEDS seeds (default 10), then the table for
# docs/RESULTS.md and the figures. OUT_DIR must not exist yet (default: results/paper-DATE-TIME);
# every experiment, plot and table must succeed.
# Usage: bench/paper_experiments.sh [BUILD_DIR] [OUT_DIR] [SEEDS]
source "$(dirname "$0")/lib.sh" "${1:-build}"
out=${2:-results/paper-$(date +%Y%m%d-%H%M%S)}
seeds=${3:-10}
[ ! -e "$out" ] || bench_fail "$out exists: give a new OUT_DIR (results of an earlier run are never mixed in)"
mkdir -p "$out"
for cfg in "$SRC"/configs/*.txtpb; do
  name=$(basename "$cfg" .txtpb)
  shipped_config_sets "$name" "$out"
  checked "$name" "$BIN/arl" experiment "$cfg" "${SETS[@]}" "${SHIPPED_SETS[@]}" --seeds "$seeds" \
    --out "$out/$name" --no-progress
  expect_file "$out/$name/summary.json"
  echo "done $name" >&2
done
plot() {  # plot FILE TITLE DIR=LABEL...
  local file=$1
  shift
  checked "plot-$file" "$BIN/arl" plot --out "$out/$file" --title "$@"
  expect_file "$out/$file"
}
plot fig4_acquisition.svg "Five-link via point: acquisition functions ($seeds seeds)" \
  "$out/five_link_vanilla=Vanilla RL" "$out/five_link_ucb=UCB" "$out/five_link_pi=PI" \
  "$out/five_link_ei=EI" "$out/five_link_hedge=Hedge" "$out/five_link_pi_paper=PI (paper recipe)"
plot fig5_lambda.svg "Five-link via point: threshold lambda (PI)" \
  "$out/five_link_lambda_0_25=lambda 0.25" "$out/five_link_lambda_0_5=lambda 0.5" \
  "$out/five_link_lambda_1_0=lambda 1" "$out/five_link_lambda_1_3=lambda 1.3" \
  "$out/five_link_lambda_1_5=lambda 1.5" "$out/five_link_lambda_2_0=lambda 2" \
  "$out/five_link_lambda_10=lambda 10"
plot fig5_lambda_predictive.svg "Five-link: lambda on sqrt(sigma^2 + beta) (PI)" \
  "$out/five_link_lambda_predictive_1_3=lambda 1.3" "$out/five_link_lambda_predictive_1_5=lambda 1.5" \
  "$out/five_link_lambda_predictive_2_0=lambda 2"
plot fig6_sparse.svg "Five-link via point: sparse vs standard acquisition" \
  "$out/five_link_pi=sparse (ours)" "$out/five_link_standard=standard"
checked table python3 "$SRC/bench/results_table.py" "$out"
tee "$out/table.md" < "$LAST_LOG"
