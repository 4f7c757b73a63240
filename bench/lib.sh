# Shared helpers of the bench scripts, so that a benchmark cannot silently time the wrong thing.
# Every command a bench times or depends on runs through `timed` or `checked`: its output goes to
# a log of its own, and when it exits non-zero or outlives BENCH_TIMEOUT the script stops at once
# with exit 1, the command line, its exit code and the last lines of its log (and of every
# background process that has died). Each run gets a fresh directory (`fresh`); results that must
# agree are compared (`same_results`); medians and ratios are computed in one place.
#
# Usage, at the top of a bench script:  source "$(dirname "$0")/lib.sh" BUILD_OR_BIN_DIR
# Sets BIN (the executables: BUILD_DIR/bin, or the directory itself if it holds `arl`), SRC (the
# source tree), WORK (a fresh directory, removed at exit unless KEEP_WORK=1) and SETS (`--set
# "$ARL_BENCH_SET"` when that variable is set: a text-format fragment merged over every config the
# bench runs, which is how bench_smoke makes each bench tiny). A script that has sourced a test
# library first (tests/compose/compose_lib.sh) keeps that library's WORK and clean-up.
set -euo pipefail
SRC=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BENCH=$(basename "$0" .sh)
BENCH_TIMEOUT=${BENCH_TIMEOUT:-900}

_bench_pids=()
_bench_logs=()
# The last lines of every background process that has ended: why a bench failed is often there.
_bench_show_ended() {
  local i
  for i in "${!_bench_pids[@]}"; do
    kill -0 "${_bench_pids[$i]}" 2> /dev/null && continue
    echo "--- background process that has ended: ${_bench_logs[$i]}"
    tail -n 10 "${_bench_logs[$i]}"
  done
}

bench_fail() {  # bench_fail MESSAGE...: stops the bench, loudly
  { echo "bench $BENCH: FAILED: $*"; _bench_show_ended; } >&2
  exit 1
}

_bench_dir=${1:?usage: source bench/lib.sh BUILD_OR_BIN_DIR}
if [ -x "$_bench_dir/bin/arl" ]; then
  BIN=$(cd "$_bench_dir/bin" && pwd)
elif [ -x "$_bench_dir/arl" ]; then
  BIN=$(cd "$_bench_dir" && pwd)
else
  bench_fail "$_bench_dir holds neither bin/arl nor arl: give a build directory (cmake --build it first)"
fi
_bench_owns_work=0
if [ -z "${WORK:-}" ]; then
  WORK=$(mktemp -d "${TMPDIR:-/tmp}/arl-bench-$BENCH.XXXXXX")
  _bench_owns_work=1
fi
SETS=()
[ -z "${ARL_BENCH_SET:-}" ] || SETS=(--set "$ARL_BENCH_SET")
_bench_count=0
_bench_main=$BASHPID

_bench_cleanup() {
  [ "$BASHPID" = "$_bench_main" ] || return 0
  local p
  for p in "${_bench_pids[@]:-}"; do [ -n "$p" ] && kill "$p" 2> /dev/null || true; done
  sleep 0.2
  for p in "${_bench_pids[@]:-}"; do [ -n "$p" ] && kill -9 "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
  if [ "${KEEP_WORK:-0}" = 1 ]; then echo "bench $BENCH: work dir $WORK" >&2; else rm -rf "$WORK"; fi
}
[ "$_bench_owns_work" = 0 ] || trap _bench_cleanup EXIT
# Fast DDS's shared-memory segments of processes killed earlier can stall discovery.
command -v fastdds > /dev/null && fastdds shm clean > /dev/null 2>&1 || true

# Where a run stands: printed first, so every figure carries its date, commit and machine.
echo "bench $BENCH: $(date -u '+%Y-%m-%d %H:%M UTC'), commit" \
  "$(git -C "$SRC" rev-parse --short HEAD 2> /dev/null || echo unknown)," \
  "$(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"

_bench_log() {  # _bench_log LABEL: sets LOG, a new log file's path (numbered in the main shell)
  _bench_count=$((_bench_count + 1))
  mkdir -p "$WORK/logs"
  LOG="$WORK/logs/$_bench_count-${1//\//_}.log"
}

_bench_command_failed() {  # RC LOG CMD...
  local rc=$1 log=$2
  shift 2
  {
    echo "bench $BENCH: FAILED: exit $rc$([ "$rc" = 124 ] && echo " (timed out after ${BENCH_TIMEOUT} s)") of:"
    printf '  %q' "$@"
    echo
    echo "--- its last lines ($log)"
    tail -n 25 "$log"
    _bench_show_ended
  } >&2
  exit 1
}

# timed ARRAY LABEL CMD...: runs CMD (output to a log), appends its wall seconds to ARRAY.
timed() {
  local -n _bench_into=$1
  local label=$2 log t0 t1 rc=0
  shift 2
  _bench_log "$label"
  log=$LOG
  t0=$(date +%s.%N)
  timeout --kill-after=10 "$BENCH_TIMEOUT" "$@" > "$log" 2>&1 || rc=$?
  t1=$(date +%s.%N)
  [ "$rc" = 0 ] || _bench_command_failed "$rc" "$log" "$@"
  _bench_into+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')")
  LAST_LOG=$log
}

# checked LABEL CMD...: runs CMD untimed, with the same failure rule; its log is $LAST_LOG.
checked() {
  local label=$1 log rc=0
  shift
  _bench_log "$label"
  log=$LOG
  timeout --kill-after=10 "$BENCH_TIMEOUT" "$@" > "$log" 2>&1 || rc=$?
  [ "$rc" = 0 ] || _bench_command_failed "$rc" "$log" "$@"
  LAST_LOG=$log
}

# background LABEL CMD...: starts CMD in the background (killed at exit; its log is shown if the
# bench fails after it died). Its PID is $LAST_PID.
background() {
  local label=$1 log
  shift
  _bench_log "$label"
  log=$LOG
  # exec in a subshell without the EXIT trap: the PID is the command's own, so signals reach it.
  (trap - EXIT; exec "$@") > "$log" 2>&1 &
  LAST_PID=$!
  _bench_pids+=("$LAST_PID")
  _bench_logs+=("$log")
}

# stop_background: ends every background process (TERM, then KILL) and forgets them.
stop_background() {
  local p
  for p in "${_bench_pids[@]:-}"; do [ -n "$p" ] && kill "$p" 2> /dev/null || true; done
  for p in "${_bench_pids[@]:-}"; do [ -n "$p" ] && { wait "$p" 2> /dev/null || true; }; done
  _bench_pids=()
  _bench_logs=()
}

# fresh NAME: a new, empty directory under WORK (never one a previous run wrote to).
fresh() { mktemp -d "$WORK/$1.XXXX"; }

# expect_file FILE: FILE exists and is not empty.
expect_file() { [ -s "$1" ] || bench_fail "expected output $1 is missing or empty"; }

# number WHAT VALUE: VALUE is a number (a figure parsed from a command's output), else fail.
number() {
  [[ "$2" =~ ^-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?$ ]] ||
    bench_fail "expected a number for $1, got '${2}'${LAST_LOG:+ (last log: $LAST_LOG)}"
  echo "$2"
}

# json_get FILE KEY: one top-level value of a JSON file (fails if the file or key is missing).
json_get() {
  expect_file "$1"
  python3 -c "import json, sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2" ||
    bench_fail "$1 has no '$2'"
}

# wall_seconds DIR: the experiment's own wall time from DIR/summary.json.
wall_seconds() { number "wall_seconds of $1" "$(json_get "$1/summary.json" wall_seconds)"; }

# same_results A B: two experiment directories agree: summary.json but its wall time, and every
# per-seed CSV (seed-K.csv, queries-K.csv) that A has.
same_results() {
  local f
  expect_file "$1/summary.json"
  expect_file "$2/summary.json"
  diff <(grep -v wall_seconds "$1/summary.json") <(grep -v wall_seconds "$2/summary.json") \
    > "$WORK/diff.txt" || { head -40 "$WORK/diff.txt" >&2; bench_fail "$1 and $2 differ (summary.json)"; }
  for f in "$1"/seed-*.csv "$1"/queries-*.csv; do
    [ -e "$f" ] || continue
    cmp -s "$f" "$2/$(basename "$f")" || bench_fail "$1 and $2 differ ($(basename "$f"))"
  done
}

# median X...: the median (the mean of the middle two for an even count).
median() {
  [ $# -gt 0 ] || bench_fail "median of nothing"
  printf '%s\n' "$@" | sort -g |
    awk '{ a[NR] = $1 } END { if (NR % 2) print a[(NR + 1) / 2]; else printf "%.4g\n", (a[NR / 2] + a[NR / 2 + 1]) / 2 }'
}

# ratio A B: A / B to three decimals.
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b == 0) exit 1; printf "%.3f\n", a / b }' ||
  bench_fail "ratio $1 / $2"; }

# shipped_config_sets NAME OUT: sets SHIPPED_SETS, the --set a shipped config needs when it runs
# as part of a batch writing to OUT/NAME. The pestle transfer starts from the box experiment's
# trial-one ratings: the batch's own (OUT/grasp_box, run before it), not the relative path of
# the config, which only exists where someone ran the box by hand.
shipped_config_sets() {
  SHIPPED_SETS=()
  if [ "$1" = grasp_pestle_transfer ]; then
    expect_file "$2/grasp_box/ratings-1.jsonl"
    SHIPPED_SETS=(--set "reward_model { prior_ratings: \"$2/grasp_box/ratings-1.jsonl\" }")
  fi
}
