# A real expert identity (certificate and key issued by the deployment's CA) with permissions
# re-signed by another CA, as an intruder who stole an expert's key and wrote itself a wider
# grant would hold. It trusts its own CA locally, so Fast DDS lets it start and it
# authenticates; the services then refuse its permissions ("Remote participant PermissionsCA
# differs from local"): it reads nothing, no service endpoint matches it, and the result equals
# the unsecured run. A granted expert identity on the same run reads the queries (the control).
source "$(dirname "$0")/common.sh" "$1" "$2"

run_plain plain
pki=$WORK/pki other=$WORK/other
"$MAKE_PKI" "$pki" reward policy worker-1 expert-programmed expert-reader 2> "$WORK/pki.log"
"$MAKE_PKI" "$other" expert-x 2>> "$WORK/pki.log"
"$MAKE_PKI" --sign-permissions-with "$other" "$pki" expert-forged 2>> "$WORK/pki.log"
# What the intruder holds passes no check of ours either.
if "$BIN/arl-sim-worker" --domain "$DOMAIN" --security "$pki/expert-forged" > "$WORK/check.log" 2>&1; then
  fail "the forged permissions passed the --security checks"
fi
grep -q "permissions.smime is not signed by the CA" "$WORK/check.log" || fail "no reason given"

start_waiting_run secure "$pki"
intruder forged --security "$pki/expert-forged" --permissions-ca "$other"
intruder reader --security "$pki/expert-reader" --only queries
sleep 3  # the handshakes, accepted or refused, are over
finish_run secure "$pki"
stop_intruder forged
stop_intruder reader
nothing_through forged
grep -q '^participant created' "$WORK/forged.txt" || fail "forged: the intruder did not start"
grep -q '^reader arl/reward_query samples=0 matched=0' "$WORK/forged.txt" ||
  fail "forged: did not try to read the queries"
grep -q '^writer arl/expert_rating written=[1-9]' "$WORK/forged.txt" ||
  fail "forged: did not try to publish ratings"
report reader
grep -q '^reader arl/reward_query samples=[1-9]' "$WORK/reader.txt" ||
  fail "control: a granted expert identity read no query of the secure run"
grep -q "PermissionsCA differs from local" "$WORK/secure.log" ||
  fail "the services did not report refusing the forged permissions"
same_summary "$WORK/plain/summary.json" "$WORK/secure/summary.json"
cmp -s "$WORK/plain/ratings-1.jsonl" "$WORK/secure/ratings-1.jsonl" ||
  fail "the secure run stored other ratings than the plain one"
echo "PASS"
