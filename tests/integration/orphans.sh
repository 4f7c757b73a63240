#!/usr/bin/env bash
# `arl run` leaves no process behind, however its front end ends (issue 21, item 1): after
# SIGHUP (a closed terminal, a dropped SSH session) and SIGTERM it stops its services, keeps the
# store and prints the --resume line, as on Ctrl-C; after SIGKILL its services get SIGTERM from
# the kernel (the parent-death signal) and stop. Each time the test lists the experiment's
# processes left (none may be). `arl run --resume` then finishes the SIGKILL-ed run with the
# uninterrupted result.
source "$(dirname "$0")/lib.sh" "$@"
CFG="$SRC/configs/via1_budget10.txtpb"
# Slower rollouts, so that each run is still going when its front end is signalled.
SET='task { via_point { time_step: 0.0005 } }'
"$BIN/arl" experiment "$CFG" --set "$SET" --out "$WORK/ref" --no-progress > /dev/null
# left E: the PIDs of processes whose command line names experiment E.
left() { pgrep -f -- "--experiment $1( |$)" || true; }
for sig in HUP TERM KILL; do
  E=orphans-$sig
  start "run_$sig" "$BIN/arl" run "$CFG" --set "$SET" --domain $DOMAIN --experiment $E \
    --workers 2 --out "$WORK/$sig" --no-progress
  pid_var=PID_run_$sig
  # Once the policy has stored a result, every child is up and the run is mid-way.
  deadline=$(( $(date +%s) + 60 ))
  until python3 - "$WORK/$sig/store/experiment.sqlite" 2> /dev/null <<'PY'
import sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
sys.exit(0 if db.execute("SELECT COUNT(*) FROM rollout_results").fetchone()[0] > 0 else 1)
PY
  do
    [ "$(date +%s)" -lt "$deadline" ] || fail "$sig: no rollout result stored within 60 s"
    kill -0 "${!pid_var}" 2> /dev/null || fail "$sig: arl run ended before the signal"
    sleep 0.1
  done
  children=$(pgrep -P "${!pid_var}" | wc -l)
  [ "$children" -ge 4 ] || fail "$sig: arl run has $children children, expected reward, policy, 2 workers, expert"
  kill -$sig "${!pid_var}"
  deadline=$(( $(date +%s) + 20 ))
  while [ -n "$(left $E)" ]; do
    [ "$(date +%s)" -lt "$deadline" ] ||
      { ps -o pid,ppid,args -p "$(left $E | paste -sd,)" >&2; fail "$sig: processes left 20 s after the front end's SIG$sig"; }
    sleep 0.1
  done
  wait "${!pid_var}" 2> /dev/null || true
  if [ "$sig" != KILL ]; then
    grep -q -- "--resume $WORK/$sig" "$WORK/run_$sig.log" ||
      { tail "$WORK/run_$sig.log"; fail "$sig: arl run did not print the --resume line"; }
  fi
  [ ! -e "$WORK/$sig/summary.json" ] || fail "$sig: the run had finished before the signal"
  echo "SIG$sig: arl run had $children children; none left"
done
"$BIN/arl" run --resume "$WORK/KILL" --domain $DOMAIN --no-progress > "$WORK/resume.log" 2>&1 ||
  { tail "$WORK/resume.log"; fail "arl run --resume after SIGKILL failed"; }
same_summary "$WORK/ref/summary.json" "$WORK/KILL/summary.json"
echo "orphans: HUP, TERM, KILL of arl run left no process; the resumed run = in-process"
