#!/usr/bin/env bash
# Two experiments on one domain stay apart; an expert that connects after the first query was
# published still receives it (and every later one), and the run still equals the in-process one;
# Ctrl-C on `arl run` stops everything; a worker of `arl run` that dies is reported and replaced.
source "$(dirname "$0")/lib.sh" "$@"
A="$SRC/configs/via1_budget10.txtpb"
B="$SRC/configs/via2_budget20.txtpb"
"$BIN/arl" experiment "$A" --out "$WORK/a-inproc" --no-progress > /dev/null
"$BIN/arl" experiment "$B" --out "$WORK/b-inproc" --no-progress > /dev/null
start runa "$BIN/arl" run "$A" --domain $DOMAIN --experiment exp-a --workers 2 --out "$WORK/a" --no-progress
start runb "$BIN/arl" run "$B" --domain $DOMAIN --experiment exp-b --workers 2 --out "$WORK/b" --no-progress
wait "$PID_runa" || { cat "$WORK/runa.log"; fail "experiment a"; }
wait "$PID_runb" || { cat "$WORK/runb.log"; fail "experiment b"; }
same_summary "$WORK/a-inproc/summary.json" "$WORK/a/summary.json"
same_summary "$WORK/b-inproc/summary.json" "$WORK/b/summary.json"

# The late expert.
E=late-expert
start reward "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$A"
start worker "$BIN/arl-sim-worker" --domain $DOMAIN --experiment $E
start policy "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$A" --out "$WORK/late" --no-progress
# Wait until the reward model reports a pending query, which nobody can answer yet.
deadline=$(( $(date +%s) + 30 ))
until "$BIN/arl" status --domain $DOMAIN --wait 0.7 | grep -A1 "experiment $E" | grep -q "1 pending"; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "no pending query appeared"
done
start expert "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $E "$A"
wait "$PID_policy" || { cat "$WORK/policy.log"; fail "late-expert experiment"; }
same_summary "$WORK/a-inproc/summary.json" "$WORK/late/summary.json"

# Ctrl-C on `arl run` stops every process it started, and says so. (A background job of a
# script starts with SIGINT ignored; arl installs its own handler.)
start runc "$BIN/arl" run "$SRC/configs/five_link_pi.txtpb" --domain $DOMAIN --experiment ctrl-c \
  --workers 2 --out "$WORK/ctrlc" --no-progress
deadline=$(( $(date +%s) + 60 ))
until "$BIN/arl" status --domain $DOMAIN --wait 0.3 | grep "experiment ctrl-c" | grep -qE "iteration ([2-9]|[1-9][0-9])"; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the ctrl-c experiment did not get going"
done
kill -INT "$PID_runc"
code=0; wait "$PID_runc" || code=$?
[ "$code" = 130 ] || { cat "$WORK/runc.log"; fail "arl run exited $code after SIGINT, not 130"; }
grep -q "interrupted" "$WORK/runc.log" || fail "no word of the interruption"
sleep 0.5
if pgrep -f "experiment ctrl-c" > /dev/null; then pgrep -af "experiment ctrl-c"; fail "processes left behind"; fi
# A worker of `arl run` that dies is reported, its rollouts go to the other, and the result
# still equals the in-process one.
start rund "$BIN/arl" run "$SRC/configs/five_link_pi.txtpb" --domain $DOMAIN --experiment crash \
  --workers 2 --out "$WORK/crash" --no-progress
deadline=$(( $(date +%s) + 60 ))
until "$BIN/arl" status --domain $DOMAIN --wait 0.3 | grep "experiment crash" | grep -qE "iteration ([2-9]|[1-9][0-9])"; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the crash experiment did not get going"
done
pkill -9 -f "worker-id crash-w2" || fail "no worker crash-w2 to kill"
wait "$PID_rund" || { cat "$WORK/rund.log"; fail "arl run failed after losing a worker"; }
grep -q "crash-w2 exited (signal 9); starting crash-w2.r1 in its place" "$WORK/rund.log" ||
  { cat "$WORK/rund.log"; fail "the lost worker was not reported"; }
"$BIN/arl" experiment "$SRC/configs/five_link_pi.txtpb" --out "$WORK/crash-inproc" --no-progress > /dev/null
same_summary "$WORK/crash-inproc/summary.json" "$WORK/crash/summary.json"
echo "isolation: 4 passed, 0 failed"
