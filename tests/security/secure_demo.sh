# Demonstration on request under DDS Security: the expert identity's grant names the request and
# the answer but not RolloutRequest (it may not send work), yet a terminal client with that
# identity gets a demonstration, because arl-policy (whose grant has RolloutRequest) dispatches
# it to the worker. The run's summary equals that of the unsecured run of the same seed.
# The experiment starts as `arl run --expert none` and the client joins once its services wait
# for an expert (start_waiting_run): a secure participant already on the domain when the services
# start can keep two of them from pairing on Fast DDS 2.9.1 (docs/DEPLOY.md "DDS Security"), and
# CI saw exactly that when the client started first. The programmed expert starts only after the
# demonstration has arrived, so the experiment cannot end before it (CI once saw a 3.4 s run do so).
source "$(dirname "$0")/common.sh" "$1" "$2"
pki=$WORK/pki
"$MAKE_PKI" "$pki" reward policy worker-1 expert-programmed expert-hana 2> "$WORK/pki.log" ||
  { cat "$WORK/pki.log"; fail "make-pki failed"; }
publishes() { sed -n '/<publish>/,/<\/publish>/p' "$pki/$1/permissions.xml" | grep -q "<topic>$2</topic>"; }
subscribes() { sed -n '/<subscribe>/,/<\/subscribe>/p' "$pki/$1/permissions.xml" | grep -q "<topic>$2</topic>"; }
publishes expert-hana arl/demonstration_request || fail "the expert may not ask for demonstrations"
subscribes expert-hana arl/demonstration || fail "the expert may not read demonstrations"
publishes expert-hana arl/rollout_request && fail "the expert may publish rollout requests"
publishes policy arl/demonstration && subscribes policy arl/demonstration_request ||
  fail "the policy service's grant lacks the demonstration topics"
publishes worker-1 arl/demonstration && fail "a worker may answer demonstrations"

run_plain plain
start_waiting_run secure "$pki"
mkfifo "$WORK/tty.in"
exec 3<> "$WORK/tty.in"
( trap - EXIT; exec "$BIN/arl-expert" tty --domain $DOMAIN --experiment sec --expert-id hana \
    --security "$pki/expert-hana" ) <&3 > "$WORK/tty.log" 2>&1 &
PIDS+=("$!")
answers() { grep -cE "Demonstration of episode 2 (arrived|refused|failed)|Demonstration not asked" "$WORK/tty.log" || true; }
deadline=$(( $(date +%s) + 60 ))
until grep -q "Demonstration of episode 2 arrived" "$WORK/tty.log"; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "no demonstration of episode 2 arrived"
  kill -0 "$PID_secure" 2> /dev/null || fail "the experiment ended with no expert to rate it"
  n=$(answers)
  echo "d 2" >&3
  until [ "$(answers)" -gt "$n" ]; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "no answer to a demonstration request"
    sleep 0.05
  done
done
grep -q "Demonstration of episode 2 arrived: re-executed on sec-w1" "$WORK/tty.log" ||
  fail "the demonstration: $(grep 'episode 2' "$WORK/tty.log" | tail -2)"
[ -e "$WORK/secure/summary.json" ] && fail "the experiment ended before its expert joined"
finish_run secure "$pki"
same_summary "$WORK/plain/summary.json" "$WORK/secure/summary.json"
exec 3>&-
echo "PASS"
