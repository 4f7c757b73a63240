#!/usr/bin/env bash
# kill -9 of arl-reward, of arl-policy, of both at once, and of a worker, at points in time drawn
# by a seeded RNG, under `arl run` (which restarts the killed process on the experiment store):
# each run's summary.json and diagnostics equal the uninterrupted run's (wall time aside), and every rating the
# model used is in the store exactly once (and none more; no more acknowledged than stored).
# Then the power-cut model: the store copied while the services run (both frozen for the copy)
# resumes with `arl run --resume` to the same result.
# Usage: crash_resume.sh BIN SRC [POINTS_PER_PROCESS] [SEED] [CONFIG] [SET]  (ctest runs 3 points
# on via2_budget20; 20 by hand; CONFIG and SET choose another experiment, e.g. five-link PI)
source "$(dirname "$0")/lib.sh" "$@"
POINTS=${3:-3}
SEED=${4:-9}
CFG=${5:-"$SRC/configs/via2_budget20.txtpb"}
SET=${6:-"seed: 1"}
CHECK="$SRC/tests/integration/store_check.py"
"$BIN/arl" experiment "$CFG" --set "$SET" --out "$WORK/ref" --no-progress > /dev/null

# The uninterrupted run over DDS, timed: kill points are drawn from [0.05 s, its duration].
t0=$(date +%s%N)
"$BIN/arl" run "$CFG" --set "$SET" --workers 2 --domain $DOMAIN --out "$WORK/plain" --no-progress \
  > "$WORK/plain.log" 2>&1 || fail "the uninterrupted run failed"
t1=$(date +%s%N)
same_summary "$WORK/ref/summary.json" "$WORK/plain/summary.json"
span_ms=$(( (t1 - t0) / 1000000 ))
echo "uninterrupted run: ${span_ms} ms"

children() { pgrep -P "$1" -x "$2" || true; }
RANDOM=$SEED
kills=0 passed=0
for target in arl-reward arl-policy both worker; do
  for k in $(seq 1 "$POINTS"); do
    delay_ms=$(( 50 + RANDOM % (span_ms > 60 ? span_ms - 50 : 10) ))
    name="$target-$k"
    "$BIN/arl" run "$CFG" --set "$SET" --workers 2 --domain $DOMAIN --out "$WORK/$name" --no-progress \
      > "$WORK/$name.log" 2>&1 &
    arl_pid=$!
    sleep "$(printf '0.%03d' "$delay_ms")"
    case $target in
      both) victims="$(children $arl_pid arl-reward) $(children $arl_pid arl-policy)" ;;
      worker) victims="$(children $arl_pid arl-sim-worker | head -1)" ;;
      *) victims="$(children $arl_pid $target)" ;;
    esac
    killed=""
    for v in $victims; do kill -9 "$v" 2>/dev/null && killed="$killed $v"; done
    wait $arl_pid || fail "$name: arl run failed after kill -9 at ${delay_ms} ms"
    [ -n "$killed" ] && kills=$((kills + 1))
    same_summary "$WORK/ref/summary.json" "$WORK/$name/summary.json"
    # The diagnostics too: a replayed iteration's come from the stored reply and results.
    cmp "$WORK/ref/diagnostics-1.csv" "$WORK/$name/diagnostics-1.csv" ||
      fail "$name: the diagnostics differ after kill -9 at ${delay_ms} ms"
    acked=$(sed -n 's/.* \([0-9]*\) ratings acknowledged as stored/\1/p' "$WORK/$name.log" |
            paste -sd+ | bc)
    line=$(python3 "$CHECK" "$WORK/$name/store/experiment.sqlite" "$WORK/$name/queries-1.csv" \
           "$acked") || fail "$name: $line"
    restarts=$(grep -c "restart [0-9]* of" "$WORK/$name.log" || true)
    echo "$name: kill -9 at ${delay_ms} ms (${killed:- nothing: already finished}), restarts $restarts, summary identical, $line"
    passed=$((passed + 1))
  done
done

# Between the commit of a rating and its ack: arl-reward dies right after the 5th rating has
# committed (a fault-injection point). The expert never gets that ack (acknowledged < stored),
# the restarted service does not ask again, and nothing is lost or stored twice.
name=commit-ack
ARL_CRASH_AFTER_RATING=5 "$BIN/arl" run "$CFG" --set "$SET" --workers 2 --domain $DOMAIN \
  --out "$WORK/$name" --no-progress > "$WORK/$name.log" 2>&1 || fail "$name: arl run failed"
grep -q "dying between the commit and the ack" "$WORK/$name.log" || fail "$name: no crash"
same_summary "$WORK/ref/summary.json" "$WORK/$name/summary.json"
acked=$(sed -n 's/.* \([0-9]*\) ratings acknowledged as stored/\1/p' "$WORK/$name.log")
line=$(python3 "$CHECK" "$WORK/$name/store/experiment.sqlite" "$WORK/$name/queries-1.csv" \
       "$acked") || fail "$name: $line"
echo "$name: arl-reward died after the 5th commit, before its ack; restarted, summary identical, $line"
passed=$((passed + 1))

# Inside a hyperparameter fit: arl-reward dies at the second evaluation of the objective in the
# fit that follows its 3rd, then (another run) its 10th stored rating (of 12): after the commit and the
# ack, with the model's new hyperparameters half-found. The restarted service replays the store
# and fits again from the same seed: identical result, nothing lost or stored twice.
for n in 3 10; do
  name=fit-$n
  ARL_CRASH_IN_FIT=$n "$BIN/arl" run "$CFG" --set "$SET" --workers 2 --domain $DOMAIN \
    --out "$WORK/$name" --no-progress > "$WORK/$name.log" 2>&1 || fail "$name: arl run failed"
  grep -q "ARL_CRASH_IN_FIT=$n: dying inside the hyperparameter fit" "$WORK/$name.log" ||
    fail "$name: no crash inside a fit"
  grep -q "restart [0-9]* of" "$WORK/$name.log" || fail "$name: arl-reward was not restarted"
  same_summary "$WORK/ref/summary.json" "$WORK/$name/summary.json"
  acked=$(sed -n 's/.* \([0-9]*\) ratings acknowledged as stored/\1/p' "$WORK/$name.log" |
          paste -sd+ | bc)
  line=$(python3 "$CHECK" "$WORK/$name/store/experiment.sqlite" "$WORK/$name/queries-1.csv" \
         "$acked") || fail "$name: $line"
  echo "$name: arl-reward died inside the fit after rating $n; restarted, summary identical, $line"
  passed=$((passed + 1))
done

# Power cut: freeze both services, copy the store files as they are on disk, let them go on.
for k in 1 2; do
  name="snapshot-$k"
  "$BIN/arl" run "$CFG" --set "$SET" --workers 2 --domain $DOMAIN --out "$WORK/$name-live" --no-progress \
    > "$WORK/$name-live.log" 2>&1 &
  arl_pid=$!
  # At a random iteration: once the live store holds that many checkpoints, both services are
  # stopped (SIGSTOP) at once, the files copied as they are, and the services let go on.
  want=$(( 1 + RANDOM % 12 ))
  python3 - "$WORK/$name-live/store" "$WORK/$name/store" $want $arl_pid <<'PY' ||
import os, shutil, signal, sqlite3, sys, time
src, dst, want, parent = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
def services():
    out = []
    for p in filter(str.isdigit, os.listdir("/proc")):
        try:
            stat = open(f"/proc/{p}/stat").read()
        except OSError:
            continue
        name, rest = stat[stat.index("(") + 1:stat.rindex(")")], stat[stat.rindex(")") + 2:]
        if rest.split()[1] == parent and name in ("arl-reward", "arl-policy"):
            out.append(int(p))
    return out
deadline = time.time() + 60
while time.time() < deadline:
    try:
        db = sqlite3.connect(f"file:{src}/experiment.sqlite?mode=ro", uri=True, timeout=1)
        n = db.execute("SELECT COUNT(*) FROM policy_checkpoints").fetchone()[0]
        db.close()
    except sqlite3.Error:
        n = 0
    if n >= want:
        pids = services()
        for p in pids:
            os.kill(p, signal.SIGSTOP)
        os.makedirs(dst)
        for f in os.listdir(src):
            if f.startswith("experiment.sqlite"):
                shutil.copy(os.path.join(src, f), dst)
        for p in pids:
            os.kill(p, signal.SIGCONT)
        sys.exit(0)
    time.sleep(0.002)
sys.exit(1)
PY
    fail "$name: the live run made no progress"
  wait $arl_pid || fail "$name: the live run failed"
  [ -e "$WORK/$name/store/experiment.sqlite" ] || fail "$name: no store to copy yet"
  "$BIN/arl" run --resume "$WORK/$name" --workers 2 --domain $DOMAIN --no-progress \
    > "$WORK/$name.log" 2>&1 || fail "$name: the copied store did not resume"
  same_summary "$WORK/ref/summary.json" "$WORK/$name/summary.json"
  line=$(python3 "$CHECK" "$WORK/$name/store/experiment.sqlite" "$WORK/$name/queries-1.csv") ||
    fail "$name: $line"
  echo "$name: copied after iteration $want, resumed, summary identical, $line"
  passed=$((passed + 1))
done
echo "crash_resume: $passed passed, 0 failed ($kills runs with a process killed, $POINTS points per target, seed $SEED)"
