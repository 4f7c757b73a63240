# A loopback capture of a secure run holds none of its ratings or task configs in clear text;
# the same capture of the unsecured run of the same seed does (the control: the search would
# find them). The needles: each stored rating as the little-endian double CDR puts on the wire,
# and the task config text every RolloutRequest and RewardQuery carries. Participant
# announcements stay in clear under DDS Security (names, certificates, permissions: see
# docs/DEPLOY.md), which is why the expert's name is not a needle.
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
echo "PASS"
