#!/usr/bin/env bash
# Issue 21, item 2: how often a secure start stalls. RUNS runs of `arl run --security PKI` of
# via1_budget5 (the run's own expert is the one already waiting: `--expert none` and a granted
# programmed expert started first), each on a fresh domain; with --intruders, six participants
# are waiting as well (no certificate, another CA's, an expired one, and three granted identities
# that only listen). With --load (the default) two CPU hogs run throughout, as a parallel build
# would. A run counts as failed when it exits non-zero or outlives its 120 s; the script reports
# the failures, the services' and the expert's participant replacements and the median run time,
# and exits 1 if any run failed (the floor is none). With --capture DIR each run is captured on
# loopback (tcpdump, the domain's ports: ARL's default transport is UDP), and the capture and the
# logs of every run in which a participant had to be replaced are kept in DIR, for
# bench/rtps_pairs.py to say which pair of participants did not finish what. With --stacks-at S
# (and --capture), the threads of the services of a run still going after S seconds are dumped
# with gdb into the run's directory, so that a stalled participant's threads can be read.
#
# Usage: bench/secure_start.sh BUILD_DIR [RUNS] [--intruders] [--no-load] [--capture DIR]
#        [--stacks-at SECONDS]
source "$(dirname "$0")/lib.sh" "$1"
RUNS=${2:-50}
shift $(( $# >= 2 ? 2 : 1 ))
INTRUDERS=0 LOAD=1 CAPTURE= STACKS_AT=
while [ $# -gt 0 ]; do
  case $1 in
    --intruders) INTRUDERS=1 ;;
    --no-load) LOAD=0 ;;
    --capture) CAPTURE=${2:?--capture DIR}; shift; mkdir -p "$CAPTURE" ;;
    --stacks-at) STACKS_AT=${2:?--stacks-at SECONDS}; shift ;;
    *) bench_fail "unknown argument $1" ;;
  esac
  shift
done
[ -z "$CAPTURE" ] || command -v tcpdump > /dev/null || bench_fail "--capture needs tcpdump"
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

failed=0 restarts=0 rejoins=0 crashes=0 hung=0 times=()
for i in $(seq 1 "$RUNS"); do
  domain=$(( 30 + i % 150 ))
  dir=$(fresh "run$i")
  tcpdump_pid=
  if [ -n "$CAPTURE" ]; then
    port=$(( 7400 + 250 * domain ))
    # Immediate mode: packets are written as they come, none lost in a buffer at the end.
    (trap - EXIT; exec tcpdump -i lo -n -U --immediate-mode -w "$dir/run.pcap" \
      "udp portrange $port-$(( port + 249 ))") > "$dir/tcpdump.log" 2>&1 &
    tcpdump_pid=$!
    for _ in $(seq 50); do grep -q "listening on" "$dir/tcpdump.log" && break; sleep 0.1; done
  fi
  waiting=()
  wait_bg() { (trap - EXIT; exec "$@") > "$dir/waiting-${#waiting[@]}.log" 2>&1 & waiting+=("$!"); }
  wait_bg "$BIN/arl-expert" programmed --domain $domain --experiment sec "$CONFIG" \
    --security "$pki/expert-programmed" "${SETS[@]}"
  if [ "$INTRUDERS" = 1 ]; then
    for who in "" "--security $other/expert-x" "--security $pki/expert-old" \
               "--security $pki/expert-w1 --only queries" "--security $pki/expert-w2 --only queries" \
               "--security $pki/expert-w3 --only queries"; do
      # shellcheck disable=SC2086
      wait_bg "$BIN/intruder" --domain $domain --seconds 200 --experiment other $who \
        --report "$dir/intruder-${#waiting[@]}.report"
    done
  fi
  sleep 1  # they are on the domain before the experiment starts
  t0=$(date +%s.%N)
  (trap - EXIT; exec timeout 120 "$BIN/arl" run "$CONFIG" --out "$dir/out" --no-progress \
    --domain $domain --experiment sec --expert none --security "$pki" "${SETS[@]}") \
    > "$dir/run.log" 2>&1 &
  run_pid=$!
  if [ -n "$STACKS_AT" ]; then
    # A run still going after STACKS_AT s may be stalled: every thread of its services, before
    # they replace their participants (at 10 s).
    sleep "$STACKS_AT"
    for svc in $(pgrep -f "arl-(policy|reward|sim-worker) .*--domain $domain( |$)" || true); do
      timeout 30 gdb -p "$svc" -batch -ex "thread apply all bt 20" > "$dir/stacks-$svc.txt" 2>&1 ||
        true
      tr '\0' ' ' < "/proc/$svc/cmdline" > "$dir/stacks-$svc.cmd" 2> /dev/null || true
    done
  fi
  if wait "$run_pid"; then
    times+=("$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')")
  else
    failed=$((failed + 1))
    echo "run $i failed:"; tail -n 5 "$dir/run.log" | sed 's/^/  /'
  fi
  restarts=$((restarts + $(grep -c 'starting again with a new participant' "$dir/run.log" || true)))
  grep 'starting again with a new participant' "$dir/run.log" | sed "s/^/  run $i: /" || true
  for p in "${waiting[@]}"; do kill "$p" 2> /dev/null || true; done
  for k in "${!waiting[@]}"; do
    # Fast DDS 2.9.1 can deadlock while deleting a secure participant whose peers leave at the
    # same moment (docs/DEPLOY.md): one that has not left within 10 s is counted and killed.
    for _ in $(seq 100); do kill -0 "${waiting[$k]}" 2> /dev/null || break; sleep 0.1; done
    if kill -0 "${waiting[$k]}" 2> /dev/null; then
      hung=$((hung + 1))
      echo "run $i: waiting process $k did not leave within 10 s of SIGTERM (killed)"
      kill -9 "${waiting[$k]}" 2> /dev/null || true
    fi
    rc=0
    wait "${waiting[$k]}" 2> /dev/null || rc=$?
    [ "$rc" = 137 ] && continue  # the kill above
    # 143: ended by our SIGTERM; anything else is a crash worth seeing.
    if [ "$rc" != 0 ] && [ "$rc" != 143 ]; then
      crashes=$((crashes + 1))
      echo "run $i: waiting process $k ended with $rc:"; tail -n 5 "$dir/waiting-$k.log" | sed 's/^/  /'
    fi
  done
  rejoins=$((rejoins + $(grep -c 'rejoining with a new participant' "$dir/waiting-0.log" || true)))
  grep 'rejoining with a new participant' "$dir/waiting-0.log" | sed "s/^/  run $i: /" || true
  if [ -n "$tcpdump_pid" ]; then
    kill -INT "$tcpdump_pid" 2> /dev/null || true
    wait "$tcpdump_pid" 2> /dev/null || true
    if grep -q 'with a new participant' "$dir"/run.log "$dir"/waiting-*.log "$dir"/out/*.log \
      2> /dev/null; then
      mkdir -p "$CAPTURE/run$i"
      cp -r "$dir"/run.pcap "$dir"/*.log "$dir"/stacks-* "$dir"/out "$CAPTURE/run$i/" 2> /dev/null ||
        true
      echo "run $i: a participant was replaced; capture kept in $CAPTURE/run$i"
    fi
    rm -f "$dir/run.pcap"
  fi
  echo "run $i: $([ ${#times[@]} -gt 0 ] && echo "${times[-1]} s" ) failures so far $failed"
done
stop_hogs
echo "secure_start: $RUNS runs (intruders $INTRUDERS, load $LOAD): $failed failed," \
  "$restarts service restart(s) (policy, reward), $rejoins expert rejoin(s), $crashes waiting process(es) crashed, $hung hung at exit, median $(median "${times[@]:-0}") s"
# The floor of issue 21 is no failure: a failed start (or a crash) fails the bench.
[ "$failed" = 0 ] && [ "$crashes" = 0 ] || bench_fail "$failed failed start(s), $crashes crash(es)"
