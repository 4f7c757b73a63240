# A loopback capture of a secure run holds none of its ratings or task configs in clear text;
# the same capture of the unsecured run of the same seed does (the control: the search would
# find them). The needles: each stored rating as the little-endian double CDR puts on the wire,
# and the task config text every RolloutRequest and RewardQuery carries. Participant
# announcements stay in clear under DDS Security (names, certificates, permissions: see
# docs/DEPLOY.md), which is why the expert's name is not a needle. The same holds for the
# shared-memory transport's segments.
source "$(dirname "$0")/common.sh" "$1" "$2"
command -v tcpdump > /dev/null || fail "tcpdump is not installed (deploy/install-deps.sh)"

# Every port of this test's domain (Fast DDS: 7400 + 250 * domain + offsets below 250).
lo_port=$((7400 + 250 * DOMAIN))
capture() {
  local name=$1; shift
  # Immediate mode: without it packets come in blocks retired after 1 s, and a run shorter than
  # that is lost when tcpdump stops.
  tcpdump -i lo -n -U --immediate-mode -w "$WORK/$name.pcap" \
    "udp portrange $lo_port-$((lo_port + 249))" > "$WORK/tcpdump-$name.log" 2>&1 &
  local tcpdump=$!
  PIDS+=("$tcpdump")
  wait_for "$WORK/tcpdump-$name.log" "listening on" 10
  run_plain "$name" "$@"
  sleep 0.5
  kill -INT "$tcpdump"
  wait "$tcpdump" 2>/dev/null || true
  [ "$(tcpdump -n -r "$WORK/$name.pcap" 2>/dev/null | wc -l)" -gt 100 ] ||
    fail "$name: the capture holds (almost) nothing"
}
# needles NAME: "ratings=N config=M" occurrences in NAME.pcap of NAME's stored ratings.
needles() {
  python3 - "$WORK/$1.pcap" "$WORK/$1/ratings-1.jsonl" << 'PY'
import json, struct, sys
data = open(sys.argv[1], "rb").read()
ratings = [json.loads(l)["rating"] for l in open(sys.argv[2]) if l.strip()]
assert ratings, "no stored rating"
n = sum(data.count(struct.pack("<d", r)) for r in ratings)
print(f"ratings={n} config={data.count(b'via_points')} stored={len(ratings)}")
PY
}

capture plain
capture secure --secure
plain=$(needles plain) secure=$(needles secure)
echo "unsecured capture: $plain"
echo "secure capture:    $secure"
[[ $plain =~ ratings=[1-9] ]] || fail "control: the unsecured capture has no rating in clear"
[[ $plain =~ config=[1-9] ]] || fail "control: the unsecured capture has no task config in clear"
[[ $secure =~ ratings=0\  ]] || fail "the secure capture holds a rating in clear ($secure)"
[[ $secure =~ config=0\  ]] || fail "the secure capture holds a task config in clear ($secure)"
same_summary "$WORK/plain/summary.json" "$WORK/secure/summary.json"

# Shared memory (FASTDDS_BUILTIN_TRANSPORTS=SHM): the security plugins protect each RTPS
# message before a transport gets it, so the segments in /dev/shm hold ciphertext too. Each run
# gets a private /dev/shm (a mount namespace), copied every 20 ms while it runs.
shm_run() {
  local name=$1; shift
  # No retry: a service that pairs with no peer within 10 s starts again with a new participant
  # (the Fast DDS 2.9.1 start-up stall, docs/DEPLOY.md "DDS Security"), so a stalled start
  # finishes late instead of failing; a failure here is a failure.
  shm_try "$name" "$@" || fail "$name: arl run over shared memory failed: $(tail -3 "$WORK/$name.log")"
  [ "$(stat -c %s "$WORK/$name.pcap")" -gt 100000 ] || fail "$name: no shared memory was seen"
}
shm_try() {
  local name=$1; shift
  unshare -m --propagation private bash -c '
    mount -t tmpfs -o size=256m tmpfs /dev/shm || exit 3
    ( while [ ! -e "$1.done" ]; do cat /dev/shm/* >> "$1.pcap" 2> /dev/null; sleep 0.02; done ) &
    FASTDDS_BUILTIN_TRANSPORTS=SHM "$2" run "$3" --out "$1" --no-progress --domain "$4"       --experiment sec "${@:5}" > "$1.log" 2>&1
    code=$?; touch "$1.done"; wait; exit $code' _ "$WORK/$name" "$BIN/arl" "$CONFIG" "$DOMAIN"     "$@"
}
shm_run shm_plain
shm_run shm_secure --security "$WORK/secure/pki"
plain=$(needles shm_plain) secure=$(needles shm_secure)
echo "unsecured /dev/shm: $plain"
echo "secure /dev/shm:    $secure"
[[ $plain =~ ratings=[1-9] ]] || fail "control: the unsecured segments have no rating in clear"
[[ $secure =~ ratings=0\  ]] || fail "the secure segments hold a rating in clear ($secure)"
[[ $secure =~ config=0\  ]] || fail "the secure segments hold a task config in clear ($secure)"
same_summary "$WORK/plain/summary.json" "$WORK/shm_secure/summary.json"
echo "PASS"
