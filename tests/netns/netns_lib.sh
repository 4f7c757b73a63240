# Helpers of the network-namespace tests: hosts made of Linux network namespaces, veth pairs and a
# bridge that this test creates and removes (also on failure). Addresses are private (10.77.x.y)
# and exist only inside the namespaces: no packet of these tests leaves the machine.
# Usage: source netns_lib.sh after tests/integration/lib.sh (which provides WORK, fail, cleanup).
# Needs root (or password-less sudo) for `ip netns`.
if [ "$(id -u)" -eq 0 ]; then ROOT=(); else ROOT=(sudo -n); fi
# A tag unique to this run: namespace, link and bridge names carry it, so runs never collide.
TAG=$(printf '%04x' $(( ($$ + RANDOM) % 65536 )))
NETNS=()
LINKS=()

netns_cleanup() {
  for l in "${LINKS[@]:-}"; do [ -n "$l" ] && "${ROOT[@]}" ip link del "$l" 2>/dev/null || true; done
  for n in "${NETNS[@]:-}"; do
    [ -n "$n" ] || continue
    # Processes still inside (a failed test) are killed before the namespace goes.
    for p in $("${ROOT[@]}" ip netns pids "$n" 2>/dev/null); do "${ROOT[@]}" kill -9 "$p" 2>/dev/null || true; done
    "${ROOT[@]}" ip netns del "$n" 2>/dev/null || true
  done
}
# lib.sh's EXIT trap runs `cleanup`; chain ours after it.
eval "lib_$(declare -f cleanup)"
cleanup() { [ "$BASHPID" = "$LIB_MAIN_PID" ] || return 0; lib_cleanup; netns_cleanup; }
trap cleanup EXIT

# ns_add NAME: a namespace with loopback up; its full name is arl-NAME-TAG.
ns_add() {
  local n="arl-$1-$TAG"
  "${ROOT[@]}" ip netns add "$n" || fail "ip netns add $n"
  NETNS+=("$n")
  "${ROOT[@]}" ip -n "$n" link set lo up
  eval "NS_${1//-/_}=$n"
}
# in_ns NAME CMD...: runs CMD inside namespace arl-NAME-TAG.
in_ns() { local n="arl-$1-$TAG"; shift; "${ROOT[@]}" ip netns exec "$n" "$@"; }

# make_lan HOST...: a "switch" namespace with a bridge (no multicast snooping: a LAN without an
# IGMP querier floods multicast) and, per HOST, a namespace arl-HOST-TAG whose eth0 is on it,
# with address 10.77.1.i (i = position in the list). PORT_<host> is the host's switch port.
make_lan() {
  ns_add sw
  in_ns sw ip link add br0 type bridge mcast_snooping 0
  in_ns sw ip link set br0 up
  local i=0 h a b
  for h in "$@"; do
    i=$((i + 1))
    ns_add "$h"
    a="arl$i$TAG"
    b="arl${i}s$TAG"
    "${ROOT[@]}" ip link add "$a" type veth peer name "$b" || fail "ip link add $a"
    LINKS+=("$a")
    "${ROOT[@]}" ip link set "$a" netns "arl-$h-$TAG"
    "${ROOT[@]}" ip link set "$b" netns "arl-sw-$TAG"
    in_ns "$h" ip link set "$a" name eth0
    in_ns "$h" ip addr add "10.77.1.$i/24" dev eth0
    in_ns "$h" ip link set eth0 up
    in_ns sw ip link set "$b" master br0 up
    eval "PORT_$h=$b"
    eval "IP_$h=10.77.1.$i"
  done
}
