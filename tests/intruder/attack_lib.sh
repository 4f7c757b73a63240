# Shared by the attack tests (issue 11): an `arl run` of a seed next to arl-intruder on the same
# loopback domain, `arl status` watched all along, and the run's result compared with the
# in-process run of the same seed. Source after ../integration/lib.sh.

# inproc NAME CFG SET: the reference, in process.
inproc() {
  "$BIN/arl" experiment "$2" --set "$3" --out "$WORK/$1" --no-progress > "$WORK/$1.out" 2>&1 ||
    fail "the in-process run failed"
}

# attacked_run NAME EXPERIMENT CFG SET [ARL RUN ARGS...]: `arl run` to the end, with
# `arl status` sampled every half second into $WORK/NAME-status.log (the last sample taken
# while the experiment's status is still published is what the test reads).
attacked_run() {
  local name=$1 e=$2 cfg=$3 set=$4; shift 4
  "$BIN/arl" run "$cfg" --set "$set" --domain $DOMAIN --experiment "$e" --out "$WORK/$name" \
    --no-progress "$@" > "$WORK/$name.log" 2>&1 &
  local run_pid=$!
  PIDS+=("$run_pid")
  : > "$WORK/$name-status.log"
  local deadline=$(( $(date +%s) + ${RUN_LIMIT:-150} ))
  while kill -0 $run_pid 2>/dev/null; do
    if [ "$(date +%s)" -ge "$deadline" ]; then
      kill -TERM $run_pid 2>/dev/null || true
      fail "$name: arl run did not finish within ${RUN_LIMIT:-150} s (stalled under attack?)"
    fi
    "$BIN/arl" status --domain $DOMAIN --wait 0.5 > "$WORK/status.tmp" 2>&1 || true
    if grep -q "experiment $e " "$WORK/status.tmp"; then
      cp "$WORK/status.tmp" "$WORK/$name-status.last"
      cat "$WORK/status.tmp" >> "$WORK/$name-status.log"
    fi
  done
  wait $run_pid || fail "$name: arl run failed"
}

# stop_intruder NAME: ends arl-intruder NAME and leaves its JSON report in $WORK/NAME.json.
stop_intruder() {
  local pid_var="PID_${1//-/_}"
  kill -TERM "${!pid_var}" 2>/dev/null || true
  wait "${!pid_var}" 2>/dev/null || true
  grep '^{' "$WORK/$1.log" | tail -1 > "$WORK/$1.json"
  [ -s "$WORK/$1.json" ] || fail "arl-intruder $1 printed no report"
}

# intruder_get NAME EXPR: a value of the intruder's report, e.g. "['results_sent']".
intruder_get() { json_get "$WORK/$1.json" "$2"; }

# rejected_count STATUS_FILE REASON: the count `arl status` showed for REASON (0 if absent).
rejected_count() {
  local n
  n=$(grep -o "$2 [0-9]*" "$1" | tail -1 | awk '{print $2}')
  echo "${n:-0}"
}
