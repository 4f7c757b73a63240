# The checks of --security DIR before a participant is created (services/common/dds/
# security.cc): each bad directory makes arl-sim-worker (and the other executables, which share
# the code) exit at once with a message naming the file and the problem, instead of Fast DDS's
# bare "initialization error".
source "$(dirname "$0")/common.sh" "$1" "$2"

pki=$WORK/pki other=$WORK/other
"$MAKE_PKI" "$pki" worker-1 worker-2 2> "$WORK/pki.log"
"$MAKE_PKI" "$other" worker-1 2>> "$WORK/pki.log"
"$MAKE_PKI" --expired "$pki" worker-old 2>> "$WORK/pki.log"
"$MAKE_PKI" --not-yet-valid "$pki" worker-future 2>> "$WORK/pki.log"
"$MAKE_PKI" --sign-permissions-with "$other" "$pki" worker-forged 2>> "$WORK/pki.log"

# variant NAME: a copy of worker-1's directory to break
variant() { rm -rf "$WORK/$1"; cp -r "$pki/worker-1" "$WORK/$1"; echo "$WORK/$1"; }
# expect DIR PATTERN: arl-sim-worker --security DIR exits 2 within 10 s saying PATTERN
expect() {
  local dir=$1 pattern=$2 code=0
  timeout 10 "$BIN/arl-sim-worker" --domain "$DOMAIN" --worker-id v --security "$dir" \
    > "$WORK/out.txt" 2>&1 || code=$?
  [ "$code" = 2 ] || { cat "$WORK/out.txt"; fail "--security $dir: exit $code, wanted 2"; }
  grep -q -- "$pattern" "$WORK/out.txt" ||
    { cat "$WORK/out.txt"; fail "--security $dir: no '$pattern' in the message"; }
  echo "ok: $(grep -o 'DDS Security.*' "$WORK/out.txt" | cut -c1-160)"
}

expect "$WORK/nowhere" "no such directory"
d=$(variant nokey); rm "$d/key.pem"
expect "$d" "missing $d/key.pem"
d=$(variant nogov); rm "$d/governance.smime"
expect "$d" "missing $d/governance.smime"
d=$(variant unreadable); rm "$d/cert.pem"; mkdir "$d/cert.pem"
expect "$d" "cannot read $d/cert.pem"
expect "$pki/worker-old" "cert.pem expired on .*2021.*valid from .*2020"
expect "$pki/worker-future" "cert.pem is not valid yet: valid from .*2099"
d=$(variant subject); cp "$pki/worker-2/permissions.smime" "$d/"
expect "$d" "grants subject 'CN=worker-2,O=ARL' but .*cert.pem is 'CN=worker-1,O=ARL'"
d=$(variant wrongkey); cp "$pki/worker-2/key.pem" "$d/"
expect "$d" "key.pem is not the private key of"
d=$(variant otherca); cp "$other/worker-1/cert.pem" "$other/worker-1/key.pem" "$d/"
expect "$d" "cert.pem (CN=worker-1,O=ARL) is not signed by the CA in"
expect "$pki/worker-forged" "permissions.smime is not signed by the CA in"
d=$(variant tampered); sed -i 's/arl\/rollout_result/arl\/expert_rating/' "$d/permissions.smime"
expect "$d" "permissions.smime is not signed by the CA in"
# Signed by the right CA, but not as text/plain: Fast DDS refuses it with a bare initialization
# error, so the check names it.
d=$(variant notext)
openssl smime -sign -in "$pki/worker-1/permissions.xml" -out "$d/permissions.smime" \
  -signer "$pki/ca.pem" -inkey "$pki/ca/ca.key"
expect "$d" "permissions.smime is signed by the CA but not as text/plain"
d=$(variant notca); cp "$pki/worker-2/cert.pem" "$d/ca.pem"
expect "$d" "ca.pem is not a CA certificate"
d=$(variant garbage); echo "not a certificate" > "$d/cert.pem"
expect "$d" "cert.pem is not a PEM certificate"
# arl run checks every identity of the run before it starts anything.
mkdir -p "$WORK/runpki"; cp -r "$pki/worker-old" "$WORK/runpki/worker-1"
code=0
timeout 20 "$BIN/arl" run "$CONFIG" --out "$WORK/run" --no-progress --domain "$DOMAIN" \
  --security "$WORK/runpki" > "$WORK/run.txt" 2>&1 || code=$?
[ "$code" = 2 ] || { cat "$WORK/run.txt"; fail "arl run with a bad PKI: exit $code"; }
grep -q "no identity 'reward'" "$WORK/run.txt" || { cat "$WORK/run.txt"; fail "arl run: no message"; }
[ -e "$WORK/run/store" ] && fail "arl run started services with a bad PKI"
# And the good directory passes (the worker starts; it is stopped after a second).
code=0
timeout 3 "$BIN/arl-sim-worker" --domain "$DOMAIN" --worker-id v --security "$pki/worker-1" \
  > "$WORK/good.txt" 2>&1 || code=$?
[ "$code" = 124 ] || { cat "$WORK/good.txt"; fail "a good --security directory was refused"; }
echo "PASS"
