#!/usr/bin/env bash
# The rating page from its container (`expert-web`, profile `web`), published on the host's
# loopback: requests without the token get 401; with it the queries arrive on the event stream,
# and a person's ratings posted to the page (here: a script, a fixed rating per query) are stored
# by the reward service in another container. The experiment, with no programmed expert, ends
# with exactly those ratings in queries-1.csv, each once in the store.
source "$(dirname "$0")/compose_lib.sh" "$@"
CONFIG=via1_budget5.txtpb
TOKEN=$(od -An -N16 -tx1 /dev/urandom | tr -d ' \n')
echo "$TOKEN" > "$WORK/web-token"
chmod 0644 "$WORK/web-token"  # read by the image's unprivileged user through the bind mount
PORT=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
ARL_WEB_TOKEN_FILE="$WORK/web-token" ARL_WEB_PORT=$PORT ARL_EXPERT_ID=carol \
  ARL_CONFIG=/opt/arl/configs/$CONFIG ARL_MIN_WORKERS=1 up --scale worker=1 --scale expert=0 expert-web \
  reward policy worker
URL="http://127.0.0.1:$PORT/"
deadline=$(( $(date +%s) + 60 ))
until [ "$(curl -s -o /dev/null -w '%{http_code}' --max-time 1 "$URL")" = 401 ]; do
  [ "$(date +%s)" -lt "$deadline" ] || cfail "the page did not answer on $URL (without token: 401 expected)"
  sleep 0.2
done
# With the token: the page itself (within 10 s; the container's first answers can be slow).
deadline=$(( $(date +%s) + 10 ))
until curl -s --max-time 5 -H "Authorization: Bearer $TOKEN" "$URL" | grep -qi "<html"; do
  [ "$(date +%s)" -lt "$deadline" ] || cfail "the page with its token is not HTML"
  sleep 0.2
done
# Rate every query as it comes: 600 + episode % 300, until the policy finishes.
python3 - "$URL" "$TOKEN" "$ARL_EXPERIMENT" > "$WORK/rater.log" 2>&1 <<'PY' &
import json, sys, time, urllib.request, urllib.error
url, token, experiment = sys.argv[1:4]
auth = {"Authorization": "Bearer " + token}
rated = set()
deadline = time.time() + 240
while time.time() < deadline:
    try:
        with urllib.request.urlopen(urllib.request.Request(url + "api/events", headers=auth), timeout=3) as s:
            for line in s:
                line = line.decode().strip()
                if not line.startswith("data:"):
                    continue
                state = json.loads(line[5:])
                for q in state.get("queries", []):
                    key = (q["experiment_id"], q["query_id"])
                    if key in rated or q["experiment_id"] != experiment:
                        continue
                    body = json.dumps({"experiment_id": q["experiment_id"], "query_id": q["query_id"],
                                       "rating": 600 + q["episode_id"] % 300, "expert_ms": 5}).encode()
                    req = urllib.request.Request(url + "api/rate", data=body, headers=auth, method="POST")
                    try:
                        urllib.request.urlopen(req, timeout=5).read()
                        rated.add(key)
                        print("rated", q["query_id"], flush=True)
                    except urllib.error.HTTPError as e:
                        print("refused", q["query_id"], e.code, e.read().decode(), flush=True)
    except (OSError, ValueError) as e:
        time.sleep(0.2)
PY
RATER=$!
PIDS+=("$RATER")
collect "$WORK/compose" 240
kill "$RATER" 2>/dev/null || true
n=$(grep -c '^rated' "$WORK/rater.log" || true)
[ "$n" -ge 1 ] || { cat "$WORK/rater.log"; cfail "no rating went through the page"; }
Q="$WORK/compose/queries-1.csv"
rows=$(( $(wc -l < "$Q") - 1 ))
[ "$rows" = "$n" ] || { cat "$Q" "$WORK/rater.log"; fail "$n ratings posted, $rows in queries-1.csv"; }
python3 - "$Q" <<'PY' || fail "queries-1.csv holds ratings the page did not post"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
bad = [r for r in rows if abs(float(r["rating"]) - (600 + int(r["episode"]) % 300)) > 1e-9
       or r["expert"] != "carol" or r["client"] != "web"]
sys.exit(1 if bad else 0)
PY
python3 "$SRC/tests/integration/store_check.py" "$WORK/compose/store/experiment.sqlite" "$Q" ||
  fail "the store does not hold each rating once"
echo "compose expert_web: $n ratings through the published page, stored once each"
