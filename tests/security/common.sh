# Shared by the DDS Security tests: lib.sh's helpers plus the PKI and intruder steps.
# Usage: source common.sh BIN_DIR SOURCE_DIR
source "$2/tests/integration/lib.sh" "$1" "$2"
CONFIG=$SRC/configs/via1_budget5.txtpb
MAKE_PKI=$SRC/deploy/security/make-pki.sh

# run_plain OUT [ARGS...]: the unsecured run of the config, with a fixed experiment id.
run_plain() {
  local out=$1; shift
  "$BIN/arl" run "$CONFIG" --out "$WORK/$out" --no-progress --domain "$DOMAIN" \
    --experiment sec "$@" > "$WORK/$out.log" 2>&1 || fail "arl run $out failed"
}

# intruder NAME ARGS...: starts the intruder in the background and waits until it has joined
# (or was refused); its report is read with intruder_report NAME after stop_intruder NAME.
intruder() {
  local name=$1; shift
  start "intr_$name" "$BIN/intruder" --domain "$DOMAIN" --seconds 120 --experiment sec \
    --report "$WORK/intr_$name.report" --progress "$WORK/intr_$name.progress" "$@"
  wait_for "$WORK/intr_$name.report" '^ready\|^participant refused' 20
}
stop_intruder() {
  local pid_var="PID_intr_$1"
  kill -TERM "${!pid_var}" 2>/dev/null || true
  wait "${!pid_var}" 2>/dev/null || true
}
# The intruder's report lines ("reader T samples=N matched=M", "writer T ...", "... refused").
intruder_report() { grep -a '^participant\|^reader\|^writer' "$WORK/intr_$1.report"; }

# report NAME: the intruder's report, into $WORK/NAME.txt and the log.
report() { intruder_report "$1" > "$WORK/$1.txt"; cat "$WORK/$1.txt" | sed "s/^/  $1: /"; }
# nothing_through NAME: every endpoint it could create got no sample and matched nobody.
nothing_through() {
  report "$1"
  if grep -v refused "$WORK/$1.txt" | grep '^reader\|^writer' | grep -v 'samples=0 matched=0$' |
    grep -v 'written=[0-9]* matched=0$' | grep -q .; then
    fail "intruder $1 got through"
  fi
}

# store_has STORE TABLE: the experiment store (read-only) has a row in TABLE (false while the
# run has not created it yet).
store_has() {
  python3 - "$1" "$2" 2> /dev/null <<'PY'
import sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
sys.exit(0 if db.execute(f"SELECT COUNT(*) FROM {sys.argv[2]}").fetchone()[0] > 0 else 1)
PY
}

# start_waiting_run NAME [PKI]: `arl run` in the background with no expert (it waits at its first
# query), so that intruders join a live experiment with queries pending. Secure with PKI. It
# returns once the first query is in the experiment's store: the services have paired (the run
# prints that it waits for an expert as it starts, before their secure handshakes are done).
# finish_run NAME [PKI] then starts the programmed expert and waits for the run to end.
# (Intruders join after the services: on Fast DDS 2.9.1 a secure participant already on the
# domain when a whole experiment starts at once sometimes kept two of the new services from
# pairing; docs/DEPLOY.md "DDS Security".)
start_waiting_run() {
  local name=$1 pki=${2:-}
  local sec=()
  [ -n "$pki" ] && sec=(--security "$pki")
  start "$name" "$BIN/arl" run "$CONFIG" --out "$WORK/$name" --no-progress --domain "$DOMAIN" \
    --experiment sec --expert none "${sec[@]}"
  wait_for "$WORK/$name.log" "waits for an expert" 20
  local store=$WORK/$name/store/experiment.sqlite deadline=$(( $(date +%s) + 60 ))
  until store_has "$store" queries; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "$name: no query in its store within 60 s"
    sleep 0.2
  done
}
finish_run() {
  local name=$1 pki=${2:-}
  local sec=()
  [ -n "$pki" ] && sec=(--security "$pki/expert-programmed")
  local pid_var="PID_$name" expert_var="PID_${name}_expert"
  # One expert process: a secure participant joining a running secure experiment sometimes
  # never pairs on Fast DDS 2.9.1 (docs/DEPLOY.md "DDS Security"), and the expert then rejoins
  # with a new participant by itself (--replace-after, 10 s by default).
  start "${name}_expert" "$BIN/arl-expert" programmed --domain "$DOMAIN" --experiment sec \
    "$CONFIG" "${sec[@]}"
  wait "${!pid_var}" || fail "arl run $name failed"
  kill -TERM "${!expert_var}" 2> /dev/null || true
  wait "${!expert_var}" 2> /dev/null || true
}
