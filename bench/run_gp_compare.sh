#!/usr/bin/env bash
# Runs the scikit-learn vs ARL GP comparison (fit with 5 starts + predict 800) and prints a table.
#   bench/run_gp_compare.sh [BUILD_DIR] [extra sklearn_gp_compare.py options, e.g. --sizes 100 200]
# BUILD_DIR defaults to build-bench next to bench/; gp_compare must be built there. Outputs (CSVs,
# ARL predictions, results.json) go to BUILD_DIR/gp_compare/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="$here/../build-bench"
if [[ $# -gt 0 && "$1" != --* ]]; then
  build="$1"
  shift
fi
binary="$build/bin/gp_compare"
if [[ ! -x "$binary" ]]; then
  echo "run_gp_compare.sh: $binary not found; build with cmake --build $build" >&2
  exit 1
fi
python3 -c "import sklearn" 2>/dev/null || {
  echo "run_gp_compare.sh: scikit-learn missing (pip install scikit-learn)" >&2
  exit 1
}
# One BLAS thread on the Python side, as ARL's Eigen code is single-threaded.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
exec python3 "$here/sklearn_gp_compare.py" --outdir "$build/gp_compare" --arl-binary "$binary" "$@"
