#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in their own build tree (build-fuzz; the main gcc
# build is untouched) and runs each for a bounded time, the config target from a seed corpus of
# the shipped configs. Prints executions and findings per target; exits non-zero on a finding
# (the inputs that found something are kept in build-fuzz/findings).
# Usage: fuzz/run.sh [SECONDS_PER_TARGET=20]
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-20}
mkdir -p build-fuzz
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DARL_FUZZ=ON \
  -DARL_BUILD_TESTS=OFF -DARL_BUILD_BENCH=OFF -DARL_WERROR=OFF > build-fuzz/build.log 2>&1 ||
  { tail -20 build-fuzz/build.log; exit 1; }
cmake --build build-fuzz -j2 --target config_fuzz store_fuzz dds_messages_fuzz \
  >> build-fuzz/build.log 2>&1 || { tail -40 build-fuzz/build.log; exit 1; }
CORPUS=$(mktemp -d); trap 'rm -rf "$CORPUS"' EXIT
mkdir -p "$CORPUS/config" "$CORPUS/store" "$CORPUS/dds"
cp configs/*.txtpb "$CORPUS/config/"
status=0
for t in config store dds; do
  target=${t}_fuzz; [ $t = dds ] && target=dds_messages_fuzz
  mkdir -p "$CORPUS/artifacts-$t"
  if build-fuzz/bin/$target "$CORPUS/$t" -max_total_time="$SECONDS_EACH" -rss_limit_mb=2048 \
       -artifact_prefix="$CORPUS/artifacts-$t/" > "$CORPUS/$t.log" 2>&1; then
    result="no findings"
  else
    result="FINDING (see above)"; status=1
    tail -30 "$CORPUS/$t.log"
    mkdir -p build-fuzz/findings && cp "$CORPUS/artifacts-$t/"* build-fuzz/findings/ 2>/dev/null || true
  fi
  execs=$(grep -o 'Done [0-9]* runs' "$CORPUS/$t.log" | grep -o '[0-9]*' || true)
  [ -n "$execs" ] || execs=$(grep -o '^#[0-9]*' "$CORPUS/$t.log" | tail -1 | tr -d '#')
  echo "fuzz $target: ${SECONDS_EACH} s, ${execs:-?} executions, $result"
done
exit $status
