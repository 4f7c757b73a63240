#!/usr/bin/env bash
# The deployment profiles of deploy/profiles/, each used for real by an experiment across network
# namespaces (one "host" per service, addresses 10.77.1.x on one bridge), each with the in-process
# result. Each host gets its copy of the profile with the placeholder addresses replaced by its own:
#   lan-multicast.xml      every host: Simple discovery over multicast, UDP on eth0 only
#   discovery-client.xml   every host a client of fast-discovery-server on the ds host
#   initial-peers.xml      unicast discovery to the listed hosts, multicast off
#   tcp-expert-*.xml       the expert reaches the reward host over TCP only (the internet case),
#                          the other hosts use lan-multicast.xml
source "$(dirname "$0")/../integration/lib.sh" "$@"
source "$(dirname "$0")/netns_lib.sh"
make_lan reward policy expert w1 ds
P="$SRC/deploy/profiles"
CONFIG="$SRC/configs/via2_budget20.txtpb"
"$BIN/arl" experiment "$CONFIG" --out "$WORK/inproc" --no-progress > /dev/null || fail "in-process"

# profile SRC OUT FROM=TO...: a copy of profile SRC with literal replacements; PEERS=a,b replaces
# the initial peers list by those addresses.
profile() {
  python3 - "$@" <<'PY' || fail "profile $1"
import re, sys
src, out, *subs = sys.argv[1:]
text = open(src).read()
for s in subs:
    old, new = s.split("=", 1)
    if old == "PEERS":
        peers = "".join(f"<locator><udpv4><address>{a}</address></udpv4></locator>" for a in new.split(","))
        text, n = re.subn(r"<initialPeersList>.*?</initialPeersList>",
                          f"<initialPeersList>{peers}</initialPeersList>", text, flags=re.S)
    elif old == "WHITELIST":
        text, n = re.subn(r"<interfaceWhiteList>.*?</interfaceWhiteList>",
                          f"<interfaceWhiteList><address>{new}</address></interfaceWhiteList>", text, flags=re.S)
    else:
        n = text.count(old)
        text = text.replace(old, new)
    if n == 0:
        sys.exit(f"{src}: nothing to replace for {old}")
open(out, "w").write(text)
PY
}
# run NAME: the experiment with each host's profile $WORK/NAME-<host>.xml.
run() {
  local e=$1 h
  local common=(--domain "$DOMAIN" --experiment "$e" "$CONFIG")
  on() { h=$1; shift; start "$e-$h" "${ROOT[@]}" ip netns exec "arl-$h-$TAG" \
           env FASTRTPS_DEFAULT_PROFILES_FILE="$WORK/$e-$h.xml" "$@"; }
  on reward "$BIN/arl-reward" "${common[@]}"
  on expert "$BIN/arl-expert" programmed "${common[@]}"
  on w1 "$BIN/arl-sim-worker" --domain "$DOMAIN" --experiment "$e" --worker-id "$e-w1"
  on policy "$BIN/arl-policy" "${common[@]}" --out "$WORK/$e" --min-workers 1 --no-progress \
    --startup-timeout 30
  local pid deadline=$(( $(date +%s) + 90 ))
  pid=$(eval echo "\$PID_${e//-/_}_policy")
  while kill -0 "$pid" 2>/dev/null; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "$e: the policy did not finish"
    sleep 0.2
  done
  wait "$pid" || fail "$e: arl-policy failed"
  for h in reward expert w1; do kill "$(eval echo "\$PID_${e//-/_}_$h")" 2>/dev/null || true; done
  if grep -l "XMLPARSER Error\|Error" "$WORK/$e"-*.log 2>/dev/null; then fail "$e: errors logged"; fi
  same_summary "$WORK/inproc/summary.json" "$WORK/$e/summary.json"
  echo "profiles: $e = in-process"
}

for h in reward policy expert w1; do
  ip=$(eval echo "\$IP_$h")
  profile "$P/lan-multicast.xml" "$WORK/lan-$h.xml" "192.168.10.11=$ip"
  profile "$P/discovery-client.xml" "$WORK/ds-$h.xml" "10.20.0.5=$IP_ds" "10.20.1.11=$ip"
  profile "$P/initial-peers.xml" "$WORK/peers-$h.xml" "WHITELIST=$ip" \
    "PEERS=$IP_reward,$IP_policy,$IP_expert,$IP_w1"
  cp "$WORK/lan-$h.xml" "$WORK/tcp-$h.xml"
done
profile "$P/tcp-expert-server.xml" "$WORK/tcp-reward.xml" "203.0.113.10=$IP_reward" "192.168.10.11=$IP_reward"
profile "$P/tcp-expert-client.xml" "$WORK/tcp-expert.xml" "203.0.113.10=$IP_reward"

# CASES: the cases to run (all by default), for development.
for c in ${CASES:-lan ds peers tcp}; do
  case $c in
    lan) run lan ;;
    ds)
      start ds "${ROOT[@]}" ip netns exec "$NS_ds" fast-discovery-server -i 0 -l "$IP_ds" -p 11811
      run ds
      kill "$PID_ds" ;;
    peers) run peers ;;
    tcp) run tcp ;;
  esac
done
# Each case proves its profile was in force: without it a participant binds to loopback only and
# reaches no other namespace; the expert's TCP profile has no UDP transport at all.
