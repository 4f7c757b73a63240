#!/usr/bin/env bash
# bench_smoke (ctest): one benchmark on a tiny setting, run twice, so that a bench that breaks is
# caught the day it breaks, and one that would time a refusal cannot pass.
#  1. As given: it must exit 0 and print a line matching PATTERN (its figure).
#  2. With every executable of BUILD_DIR/bin broken, as a mistyped option in the bench would break
#     it (each replaced by a wrapper that passes the unknown flag --bench-smoke-broken first; with
#     --break-env VAR=VALUE, that environment instead, for benches whose executables run in
#     containers): it must exit non-zero and show the failed command's own words about
#     bench-smoke-broken (its last lines), not merely a figure of a command that did nothing.
# Usage: bench/smoke.sh BUILD_DIR PATTERN [--break-env VAR=VALUE] -- COMMAND...
#        (@BIN@ in COMMAND stands for the directory of executables: BUILD_DIR/bin, or the broken one;
#        @OUT@ for an output directory that does not exist yet, a new one for each of the two runs)
set -euo pipefail
build=$(cd "$1" && pwd)
pattern=$2
shift 2
break_env=""
if [ "$1" = --break-env ]; then break_env=$2; shift 2; fi
[ "$1" = -- ] || { echo "usage: smoke.sh BUILD_DIR PATTERN [--break-env VAR=VALUE] -- COMMAND..." >&2; exit 2; }
shift
work=$(mktemp -d "${TMPDIR:-/tmp}/arl-bench-smoke.XXXXXX")
trap 'rm -rf "$work"' EXIT
export ARL_BENCH_OUT=$work  # where a bench that keeps its outputs writes them
bin_dir=$build/bin
substitute() {  # substitute OUT COMMAND...: cmd=(COMMAND with @BIN@ and @OUT@ replaced)
  local out=$1 a b
  shift
  cmd=()
  for a in "$@"; do
    b=${a//@BIN@/$bin_dir}
    cmd+=("${b//@OUT@/$out}")
  done
}
substitute "$work/out-ok" "$@"
echo "== as given: ${cmd[*]}"
rc=0
"${cmd[@]}" > "$work/ok.log" 2>&1 || rc=$?
cat "$work/ok.log"
[ "$rc" = 0 ] || { echo "SMOKE FAIL: the bench exited $rc on a tiny setting" >&2; exit 1; }
grep -Eq -- "$pattern" "$work/ok.log" ||
  { echo "SMOKE FAIL: the bench printed no line matching '$pattern'" >&2; exit 1; }

if [ -n "$break_env" ]; then
  env_args=("$break_env")
else
  env_args=()
  bin_dir=$work/broken-bin
  mkdir -p "$bin_dir"
  for f in "$build"/bin/*; do
    [ -f "$f" ] && [ -x "$f" ] || continue
    printf '#!/bin/sh\nexec %q --bench-smoke-broken "$@"\n' "$f" > "$bin_dir/$(basename "$f")"
    chmod +x "$bin_dir/$(basename "$f")"
  done
fi
substitute "$work/out-broken" "$@"
echo "== broken (${break_env:-every executable given --bench-smoke-broken}): ${cmd[*]}"
rc=0
env "${env_args[@]}" "${cmd[@]}" > "$work/broken.log" 2>&1 || rc=$?
tail -n 40 "$work/broken.log"
[ "$rc" != 0 ] || { echo "SMOKE FAIL: the bench exited 0 with its commands broken" >&2; exit 1; }
grep -q -- "bench-smoke-broken\|bench_smoke_broken" "$work/broken.log" ||
  { echo "SMOKE FAIL: the bench failed (exit $rc) without showing the failed command's output" >&2; exit 1; }
echo "smoke: ok (figure printed as given; exit $rc, the failure shown, when broken)"
