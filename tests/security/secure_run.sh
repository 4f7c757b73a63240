# `arl run --secure` (a PKI made for the run) completes with the summary of the unsecured run of
# the same seed; the PKI it made has the documented layout, a CA with basicConstraints CA:true
# and private keys readable by their owner only; `arl status` sees a secure experiment only with
# the status identity.
source "$(dirname "$0")/common.sh" "$1" "$2"

run_plain plain
run_plain secure --secure
same_summary "$WORK/plain/summary.json" "$WORK/secure/summary.json"
cmp -s "$WORK/plain/ratings-1.jsonl" "$WORK/secure/ratings-1.jsonl" ||
  fail "the secure run stored other ratings than the plain one"
grep -q "DDS Security on" "$WORK/secure.log" || fail "arl run --secure did not say security is on"

pki=$WORK/secure/pki
for role in reward policy worker-1 expert-programmed; do
  for f in ca.pem governance.smime cert.pem key.pem permissions.smime; do
    [ -f "$pki/$role/$f" ] || fail "missing $pki/$role/$f"
  done
  [ "$(stat -c %a "$pki/$role/key.pem")" = 600 ] || fail "$role/key.pem is not mode 0600"
  openssl verify -CAfile "$pki/ca.pem" "$pki/$role/cert.pem" > /dev/null ||
    fail "$role/cert.pem does not verify against the CA"
done
[ "$(stat -c %a "$pki/ca/ca.key")" = 600 ] || fail "ca/ca.key is not mode 0600"
openssl x509 -in "$pki/ca.pem" -noout -text | grep -A1 "Basic Constraints: critical" |
  grep -q "CA:TRUE" || fail "the CA certificate lacks basicConstraints=critical,CA:true"
# The grants are the roles' own: a worker may not write ratings, an expert may not send work.
grep -q "arl/expert_rating" "$pki/worker-1/permissions.xml" &&
  fail "worker-1's grant names arl/expert_rating"
sed -n '/<publish>/,/<\/publish>/p' "$pki/expert-programmed/permissions.xml" |
  grep -q "arl/rollout_request" && fail "the expert may publish rollout requests"

# `arl status` sees a secure experiment only with an identity granted the status topics.
"$MAKE_PKI" "$pki" status 2> /dev/null
start_waiting_run live "$pki"
sleep 2  # handshakes
"$BIN/arl" status --domain "$DOMAIN" --wait 3 --security "$pki/status" > "$WORK/status_ok.txt" 2>&1 ||
  { cat "$WORK/status_ok.txt"; fail "arl status --security failed"; }
grep -q "experiment sec " "$WORK/status_ok.txt" || { cat "$WORK/status_ok.txt"; fail "arl status with the status identity did not see the experiment"; }
"$BIN/arl" status --domain "$DOMAIN" --wait 3 > "$WORK/status_open.txt" 2>&1 || true
grep -q "experiment sec " "$WORK/status_open.txt" && { cat "$WORK/status_open.txt"; fail "arl status without an identity saw the secure experiment"; }
finish_run live "$pki"
echo "PASS"
