#!/usr/bin/env bash
# Issue 21, item 2: how often a secure start stalls. RUNS runs of `arl run --security PKI` of
# via1_budget5 (the run's own expert is the one already waiting: `--expert none` and a granted
# programmed expert started first), each on a fresh domain; with --intruders, six participants
# are waiting as well (no certificate, another CA's, an expired one, and three granted identities
# that only listen). With --load (the default) two CPU hogs run throughout, as a parallel build
# would. A run counts as failed when it exits non-zero or outlives its 120 s; the script reports
# the failures, the services' and the expert's participant replacements and the median run time,
# and exits 1 if any run failed (the floor is none).
#
# Usage: bench/secure_start.sh BUILD_DIR [RUNS] [--intruders] [--no-load]
source "$(dirname "$0")/lib.sh" "$1"
RUNS=${2:-50}
shift $(( $# >= 2 ? 2 : 1 ))
INTRUDERS=0 LOAD=1
for a in "$@"; do
  case $a in
    --intruders) INTRUDERS=1 ;;
    --no-load) LOAD=0 ;;
    *) bench_fail "unknown argument $a" ;;
  esac
done
CONFIG=$SRC/configs/via1_budget5.txtpb
MAKE_PKI=$SRC/deploy/security/make-pki.sh
pki=$WORK/pki other=$WORK/other
checked pki "$MAKE_PKI" "$pki" reward policy worker-1 expert-programmed expert-w1 expert-w2 \
  expert-w3 status
checked pki-other "$MAKE_PKI" "$other" expert-x
checked pki-expired "$MAKE_PKI" --expired "$pki" expert-old
hogs=()
if [ "$LOAD" = 1 ]; then
  for _ in 1 2; do (trap - EXIT; exec sha256sum /dev/zero) & hogs+=("$!"); done
fi
stop_hogs() { for p in "${hogs[@]:-}"; do [ -n "$p" ] && kill "$p" 2> /dev/null || true; done; }
trap 'stop_hogs; _bench_cleanup' EXIT

failed=0 restarts=0 rejoins=0 crashes=0 times=()
for i in $(seq 1 "$RUNS"); do
  domain=$(( 30 + i % 150 ))
  dir=$(fresh "run$i")
  waiting=()
  wait_bg() { (trap - EXIT; exec "$@") > "$dir/waiting-${#waiting[@]}.log" 2>&1 & waiting+=("$!"); }
  wait_bg "$BIN/arl-expert" programmed --domain $domain --experiment sec "$CONFIG" \
    --security "$pki/expert-programmed" "${SETS[@]}"
  if [ "$INTRUDERS" = 1 ]; then
    for who in "" "--security $other/expert-x" "--security $pki/expert-old" \
               "--security $pki/expert-w1" "--security $pki/expert-w2" "--security $pki/expert-w3"; do
      # shellcheck disable=SC2086
      wait_bg "$BIN/intruder" --domain $domain --seconds 200 --experiment other $who \
        --report "$dir/intruder-${#waiting[@]}.report"
    done
  fi
  sleep 1  # they are on the domain before the experiment starts
  t0=$(date +%s.%N)
  if timeout 120 "$BIN/arl" run "$CONFIG" --out "$dir/out" --no-progress --domain $domain \
       --experiment sec --expert none --security "$pki" "${SETS[@]}" > "$dir/run.log" 2>&1; then
    times+=("$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')")
  else
    failed=$((failed + 1))
    echo "run $i failed:"; tail -n 5 "$dir/run.log" | sed 's/^/  /'
  fi
  restarts=$((restarts + $(grep -c 'starting again with a new participant' "$dir/run.log" || true)))
  grep 'starting again with a new participant' "$dir/run.log" | sed "s/^/  run $i: /" || true
  for p in "${waiting[@]}"; do kill "$p" 2> /dev/null || true; done
  for k in "${!waiting[@]}"; do
    rc=0
    wait "${waiting[$k]}" 2> /dev/null || rc=$?
    # 143: ended by our SIGTERM; anything else is a crash worth seeing.
    if [ "$rc" != 0 ] && [ "$rc" != 143 ]; then
      crashes=$((crashes + 1))
      echo "run $i: waiting process $k ended with $rc:"; tail -n 5 "$dir/waiting-$k.log" | sed 's/^/  /'
    fi
  done
  rejoins=$((rejoins + $(grep -c 'rejoining with a new participant' "$dir/waiting-0.log" || true)))
  grep 'rejoining with a new participant' "$dir/waiting-0.log" | sed "s/^/  run $i: /" || true
  echo "run $i: $([ ${#times[@]} -gt 0 ] && echo "${times[-1]} s" ) failures so far $failed"
done
stop_hogs
echo "secure_start: $RUNS runs (intruders $INTRUDERS, load $LOAD): $failed failed," \
  "$restarts service restart(s) (policy, reward), $rejoins expert rejoin(s), $crashes waiting process(es) crashed, median $(median "${times[@]:-0}") s"
# The floor of issue 21 is no failure: a failed start (or a crash) fails the bench.
[ "$failed" = 0 ] && [ "$crashes" = 0 ] || bench_fail "$failed failed start(s), $crashes crash(es)"
