#!/usr/bin/env bash
# Reproduces the paper's simulated evaluation (§IV-A, Fig. 4-6, Table II) with the shipped
# configs: every config in configs/ over SEEDS seeds (default 10), then the table for
# docs/RESULTS.md and the figures. Usage: bench/paper_experiments.sh [BUILD_DIR] [OUT_DIR] [SEEDS]
set -euo pipefail
build=${1:-build}
out=${2:-results/paper}
seeds=${3:-10}
arl="$build/bin/arl"
mkdir -p "$out"
for cfg in configs/*.txtpb; do
  name=$(basename "$cfg" .txtpb)
  "$arl" experiment "$cfg" --seeds "$seeds" --out "$out/$name" --no-progress
done
"$arl" plot --out "$out/fig4_acquisition.svg" --title "Five-link via point: acquisition functions (10 seeds)" \
  "$out/five_link_vanilla=Vanilla RL" "$out/five_link_ucb=UCB" "$out/five_link_pi=PI" \
  "$out/five_link_ei=EI" "$out/five_link_hedge=Hedge" "$out/five_link_pi_paper=PI (paper recipe)"
"$arl" plot --out "$out/fig5_lambda.svg" --title "Five-link via point: threshold lambda (PI)" \
  "$out/five_link_lambda_0_25=lambda 0.25" "$out/five_link_lambda_0_5=lambda 0.5" \
  "$out/five_link_lambda_1_0=lambda 1" "$out/five_link_lambda_1_3=lambda 1.3" \
  "$out/five_link_lambda_1_5=lambda 1.5" "$out/five_link_lambda_2_0=lambda 2" \
  "$out/five_link_lambda_10=lambda 10"
"$arl" plot --out "$out/fig5_lambda_predictive.svg" --title "Five-link: lambda on sqrt(sigma^2 + beta) (PI)" \
  "$out/five_link_lambda_predictive_1_3=lambda 1.3" "$out/five_link_lambda_predictive_1_5=lambda 1.5" \
  "$out/five_link_lambda_predictive_2_0=lambda 2"
"$arl" plot --out "$out/fig6_sparse.svg" --title "Five-link via point: sparse vs standard acquisition" \
  "$out/five_link_pi=sparse (ours)" "$out/five_link_standard=standard"
python3 bench/results_table.py "$out" > "$out/table.md"
cat "$out/table.md"
