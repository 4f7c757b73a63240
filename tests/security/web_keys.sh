# The rating page under DDS Security: arl-expert web joins with an expert identity (and only
# an expert identity works: with a worker's it stops, naming the missing grant), a rating given
# through the page reaches the secure reward service, and nothing the page serves (assets,
# event stream, rating responses) holds any key, certificate or path of the identity.
source "$(dirname "$0")/common.sh" "$1" "$2"
command -v curl > /dev/null || fail "curl is not installed"

pki=$WORK/pki
"$MAKE_PKI" "$pki" reward policy worker-1 expert-alice 2> "$WORK/pki.log"
CFG=$SRC/configs/via1_budget10.txtpb
SET='query { budget: 2 initial_ratings: 1 scale_min: 0 scale_max: 1000 }'
E=webkeys

# A worker's identity may not publish ratings: the page does not start.
code=0
timeout 20 "$BIN/arl-expert" web --domain "$DOMAIN" --experiment $E --expert-id alice \
  --listen 127.0.0.1:0 --security "$pki/worker-1" > "$WORK/wrong.log" 2>&1 || code=$?
[ "$code" = 2 ] || { cat "$WORK/wrong.log"; fail "arl-expert web ran with a worker identity"; }
grep -q "grant subscribe on 'arl/reward_query'" "$WORK/wrong.log" ||
  { cat "$WORK/wrong.log"; fail "no message naming the missing grant"; }

start reward "$BIN/arl-reward" --domain "$DOMAIN" --experiment $E "$CFG" --set "$SET" \
  --security "$pki/reward"
start worker "$BIN/arl-sim-worker" --domain "$DOMAIN" --worker-id $E-w1 --experiment $E \
  --security "$pki/worker-1"
start web "$BIN/arl-expert" web --domain "$DOMAIN" --experiment $E --expert-id alice \
  --listen 127.0.0.1:0 --security "$pki/expert-alice"
wait_for "$WORK/web.log" "rating page for alice at http://127.0.0.1:" 30
URL=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/web.log")
start policy "$BIN/arl-policy" --domain "$DOMAIN" --experiment $E "$CFG" --set "$SET" \
  --set 'total_rollouts: 60' --out "$WORK/out" --no-progress --security "$pki/policy"

mkdir -p "$WORK/served"
deadline=$(($(date +%s) + 40))
until { curl -s -N --max-time 1 "${URL}api/events" || true; } > "$WORK/served/events1" &&
  grep -q '"query_id"' "$WORK/served/events1"; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "no query reached the page over secure DDS"
done
for a in "" app.js style.css; do
  curl -s --max-time 5 "${URL}$a" > "$WORK/served/asset_${a:-index}" || fail "GET /$a failed"
done
grep -q '<script' "$WORK/served/asset_index" || fail "the page's index did not come back"
# Rate every pending query through the page until the experiment ends.
rated=0
while kill -0 "$PID_policy" 2> /dev/null; do
  { curl -s -N --max-time 1 "${URL}api/events" || true; } > "$WORK/served/events"
  cat "$WORK/served/events" >> "$WORK/served/events_all"
  q=$(python3 -c '
import json, sys
states = [l[5:] for l in open(sys.argv[1]) if l.startswith("data:")]
queries = json.loads(states[-1]).get("queries", []) if states else []
print(queries[0]["query_id"] if queries else "")' "$WORK/served/events" 2> /dev/null || true)
  [ -n "$q" ] || continue
  curl -s --max-time 5 -X POST --data-binary \
    "{\"experiment_id\":\"$E\",\"query_id\":$q,\"rating\":700,\"expert_ms\":10}" \
    "${URL}api/rate" >> "$WORK/served/rate_responses" || true
  rated=$((rated + 1))
  [ "$rated" -lt 40 ] || fail "the experiment did not end after 40 ratings"
done
wait "$PID_policy" || fail "arl-policy failed"
grep -q ',700,.*alice' "$WORK/out/queries-1.csv" ||
  { cat "$WORK/out/queries-1.csv"; fail "no rating of alice's reached the secure reward service"; }

# Nothing served holds key material or where it lives.
key_line=$(sed -n 2p "$pki/expert-alice/key.pem")
cert_line=$(sed -n 2p "$pki/expert-alice/cert.pem")
for needle in "PRIVATE KEY" "BEGIN CERTIFICATE" "$key_line" "$cert_line" "key.pem" \
  "permissions.smime" "$pki" "file://"; do
  if grep -rqF -- "$needle" "$WORK/served"; then
    fail "the page served '$needle' ($(grep -rlF -- "$needle" "$WORK/served"))"
  fi
done
[ -s "$WORK/served/rate_responses" ] || fail "no rating response was captured"
echo "PASS"
