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
  start "intr_$name" "$BIN/intruder" --domain "$DOMAIN" --seconds 120 --experiment sec "$@"
  wait_for "$WORK/intr_$name.log" '^ready\|^participant refused' 20
}
stop_intruder() {
  local pid_var="PID_intr_$1"
  kill -TERM "${!pid_var}" 2>/dev/null || true
  wait "${!pid_var}" 2>/dev/null || true
}
# The intruder's report lines ("reader T samples=N matched=M", "writer T ...", "... refused").
intruder_report() { grep -a '^participant\|^reader\|^writer' "$WORK/intr_$1.log"; }
