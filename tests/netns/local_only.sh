#!/usr/bin/env bash
# Local stays local: `arl run` (every service on this machine) sends nothing on any interface but
# loopback. The run happens inside a fresh network namespace that, like a lab PC, has a LAN
# interface (a veth with an address and a default route) besides loopback; a capture on the far
# end of that veth must see no UDP at all. The control run, with ARL_DDS_INTERFACES=all, must be
# seen on the same capture (RTPS packets), so an empty capture means "nothing sent", not "the
# capture saw nothing".
source "$(dirname "$0")/../integration/lib.sh" "$@"
source "$(dirname "$0")/netns_lib.sh"

ns_add host
ns_add lan
veth_host="arlh$TAG"
veth_lan="arll$TAG"
"${ROOT[@]}" ip link add "$veth_host" type veth peer name "$veth_lan" || fail "ip link add veth"
LINKS+=("$veth_host")
"${ROOT[@]}" ip link set "$veth_host" netns "$NS_host"
"${ROOT[@]}" ip link set "$veth_lan" netns "$NS_lan"
in_ns host ip addr add 10.77.250.1/24 dev "$veth_host"
in_ns host ip link set "$veth_host" up multicast on
in_ns host ip route add default via 10.77.250.2
in_ns lan ip addr add 10.77.250.2/24 dev "$veth_lan"
in_ns lan ip link set "$veth_lan" up

CONFIG="$SRC/configs/via1_budget5.txtpb"
"$BIN/arl" experiment "$CONFIG" --out "$WORK/inproc" --no-progress > /dev/null || fail "in-process run"

# capture NAME ENV...: `arl run` inside the host namespace with ENV, captured on the LAN side.
capture() {
  local name=$1; shift
  # Started directly (not through a shell function) so that $! is tcpdump itself. Immediate
  # mode: without it the kernel hands packets over in blocks retired by a 1 s timeout, and a
  # run shorter than that is lost when tcpdump is stopped (an empty capture that proves nothing).
  "${ROOT[@]}" ip netns exec "$NS_lan" tcpdump -i "$veth_lan" -n -U --immediate-mode \
    -w "$WORK/$name.pcap" udp \
    > "$WORK/tcpdump-$name.log" 2>&1 &
  local tcpdump=$!
  PIDS+=("$tcpdump")
  wait_for "$WORK/tcpdump-$name.log" "listening on" 10
  in_ns host env "$@" "$BIN/arl" run "$CONFIG" --workers 2 --domain "$DOMAIN" \
    --out "$WORK/$name" --no-progress > "$WORK/$name.log" 2>&1 || fail "arl run ($name)"
  sleep 0.5  # a last announcement in flight reaches the capture
  "${ROOT[@]}" kill -INT "$tcpdump"
  wait "$tcpdump" 2>/dev/null || true
  same_summary "$WORK/inproc/summary.json" "$WORK/$name/summary.json"
}
# count PCAP FILTER: packets of the capture that match FILTER.
count() { tcpdump -n -r "$1" "$2" 2>/dev/null | wc -l; }
# RTPS packets start their UDP payload with the protocol id "RTPS".
rtps='udp[8:4] = 0x52545053'

capture local
n_udp=$(count "$WORK/local.pcap" udp)
[ "$n_udp" -eq 0 ] || { tcpdump -n -r "$WORK/local.pcap" 2>/dev/null | head; fail "a local run sent $n_udp UDP packets out of the LAN interface"; }

capture control ARL_DDS_INTERFACES=all
n_ctl=$(count "$WORK/control.pcap" "$rtps")
[ "$n_ctl" -gt 0 ] || fail "control: a run on every interface was not seen on the capture"

# A bad interface name is refused with a message naming it, before anything is sent.
if ARL_DDS_INTERFACES=nosuch0 "$BIN/arl-sim-worker" --domain "$DOMAIN" > "$WORK/bad.log" 2>&1; then
  fail "ARL_DDS_INTERFACES=nosuch0 was accepted"
fi
grep -q "nosuch0" "$WORK/bad.log" || fail "the error does not name the interface: $(cat "$WORK/bad.log")"
echo "local_only: local run 0 UDP packets on the LAN interface; control run $n_ctl RTPS packets"
