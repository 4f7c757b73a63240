#!/usr/bin/env bash
# Runs the scikit-learn vs ARL GP comparison (fit with 5 starts + predict 800) and prints a table.
#   bench/run_gp_compare.sh [BUILD_DIR] [extra sklearn_gp_compare.py options, e.g. --sizes 100 200]
# BUILD_DIR defaults to build; gp_compare must be built there. scikit-learn comes from a venv
# (ARL_BENCH_VENV, default BUILD_DIR/bench-venv), made on first use from bench/requirements.txt
# (pinned versions, PyPI). Outputs (CSVs, ARL predictions, results.json) go to a fresh
# gp_compare.XXXX under ARL_BENCH_OUT (default BUILD_DIR), printed at the end.
build=build
if [[ $# -gt 0 && "$1" != --* ]]; then
  build=$1
  shift
fi
source "$(dirname "$0")/lib.sh" "$build"
[ -x "$BIN/gp_compare" ] || bench_fail "$BIN/gp_compare not found: build it (cmake --build $build --target gp_compare)"
venv=${ARL_BENCH_VENV:-$(dirname "$BIN")/bench-venv}
if ! "$venv/bin/python" -c "import sklearn" 2> /dev/null; then
  checked venv python3 -m venv "$venv"
  checked pip "$venv/bin/pip" install --quiet --disable-pip-version-check -r "$SRC/bench/requirements.txt"
fi
# One BLAS thread on the Python side, as ARL's Eigen code is single-threaded.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
outdir=$(mktemp -d "${ARL_BENCH_OUT:-$(dirname "$BIN")}/gp_compare.XXXX")
checked compare "$venv/bin/python" "$SRC/bench/sklearn_gp_compare.py" --outdir "$outdir" \
  --arl-binary "$BIN/gp_compare" "$@"
cat "$LAST_LOG"
expect_file "$outdir/results.json"
echo "outputs: $outdir"
