# Shared helpers of the integration tests: real processes talking over DDS on this machine.
# Usage: source lib.sh BIN_DIR SOURCE_DIR; every test gets its own DDS domain and work dir.
set -euo pipefail
BIN=$1
SRC=$2
WORK=$(mktemp -d "${TMPDIR:-/tmp}/arl-it.XXXXXX")
# A domain per test run, so tests running at once (or a developer's services) don't mix.
DOMAIN=$(( (RANDOM % 200) + 20 ))
PIDS=()
# Shared-memory segments of processes killed earlier (kill -9 is part of these tests) can stall a
# new participant's discovery; Fast DDS's own tool removes the ones no live process holds.
command -v fastdds > /dev/null && fastdds shm clean > /dev/null 2>&1 || true

# The shell that sourced this file: only it cleans up. A subshell (a command substitution, a
# backgrounded command not yet exec'd) can run the EXIT trap too, and must not kill the test's
# processes or remove its work dir under it.
LIB_MAIN_PID=$BASHPID
cleanup() {
  [ "$BASHPID" = "$LIB_MAIN_PID" ] || return 0
  for p in "${PIDS[@]:-}"; do [ -n "$p" ] && kill "$p" 2>/dev/null || true; done
  sleep 0.3
  for p in "${PIDS[@]:-}"; do [ -n "$p" ] && kill -9 "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  if [ "${KEEP_WORK:-0}" = 1 ]; then echo "work dir: $WORK"; else rm -rf "$WORK"; fi
}
trap cleanup EXIT

# fail MESSAGE: reports, with the last lines of every process's log, so a failure on a CI machine
# can be diagnosed from its output alone.
fail() {
  echo "FAIL: $*" >&2
  for log in "$WORK"/*.log; do
    [ -e "$log" ] || continue
    echo "--- $(basename "$log") (last 15 lines)" >&2
    tail -n 15 "$log" >&2
  done
  exit 1
}

# start NAME CMD...: runs CMD in the background with its output in $WORK/NAME.log
start() {
  local name=$1; shift
  # exec in a subshell without our EXIT trap: the recorded PID is the command's own (signals
  # reach it), and a child that bash did not exec could otherwise run cleanup when signalled.
  ( trap - EXIT; exec "$@" ) > "$WORK/$name.log" 2>&1 &
  PIDS+=("$!")
  eval "PID_${name//-/_}=$!"
}

# policies_done_once E...: waits for the arl-policy of each experiment E (started as policy-E, with
# --out $WORK/E) and fails if it failed or if its queries-1.csv holds an episode twice.
policies_done_once() {
  local E pid q dup
  for E in "$@"; do
    pid=$(eval echo "\$PID_policy_${E//-/_}")
    wait "$pid" || fail "arl-policy of $E failed"
    q="$WORK/$E/queries-1.csv"
    dup=$(awk -F, 'NR > 1 {print $2}' "$q" | sort | uniq -d)
    [ -z "$dup" ] || { cat "$q"; fail "$E: episode(s) $dup stored twice"; }
  done
}

# same_summary A B: the two summary.json files agree in everything but wall_seconds.
same_summary() {
  diff <(grep -v wall_seconds "$1") <(grep -v wall_seconds "$2") > "$WORK/diff.txt" ||
    { cat "$WORK/diff.txt" | head -40; fail "$1 and $2 differ"; }
}

json_get() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval('d'+sys.argv[2]))" "$@"; }

# wait_for FILE PATTERN SECONDS
wait_for() {
  local deadline=$(( $(date +%s) + $3 ))
  until grep -q "$2" "$1" 2>/dev/null; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "timed out waiting for '$2' in $1"
    sleep 0.1
  done
}

# web_first_query CFG SET E EXPERT TEST_PY SHOTS: one experiment E over DDS (arl-reward, one ODE
# worker, arl-expert web for EXPERT, arl-policy) whose first query TEST_PY (headless Chromium:
# TEST_PY URL SHOTS) checks as drawn and rates 500; the rating must be stored under EXPERT.
web_first_query() {
  local cfg=$1 set=$2 e=$3 expert=$4 test_py=$5 shots=$6 url
  start reward "$BIN/arl-reward" --domain $DOMAIN --experiment "$e" "$cfg" --set "$set"
  start worker "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id "$e-w1" --experiment "$e"
  start web "$BIN/arl-expert" web --domain $DOMAIN --experiment "$e" --expert-id "$expert" \
    --listen 127.0.0.1:0
  wait_for "$WORK/web.log" "rating page for $expert at http://127.0.0.1:" 30
  url=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/web.log")
  start policy "$BIN/arl-policy" --domain $DOMAIN --experiment "$e" "$cfg" --set "$set" \
    --out "$WORK/out" --no-progress
  /usr/bin/python3 "$test_py" "$url" "$shots" > "$WORK/browser.log" 2>&1 ||
    { cat "$WORK/browser.log"; fail "the browser side failed (screenshots in $shots)"; }
  cat "$WORK/browser.log"
  wait "$PID_policy" || fail "arl-policy failed"
  awk -F, -v who="$expert" 'NR == 2 && $3 == 500 && $5 == who && $6 == "web" { ok = 1 } END { exit !ok }' \
    "$WORK/out/queries-1.csv" || { cat "$WORK/out/queries-1.csv"; fail "the rating of 500 is not stored"; }
}
