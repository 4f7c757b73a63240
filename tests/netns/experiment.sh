#!/usr/bin/env bash
# The experiment with every service on its own "host": a network namespace per service, each with
# an eth0 (one end of a veth pair) on a bridge in a switch namespace, own address 10.77.1.x,
# multicast discovery as on a LAN. Checks:
#   1. the result is the in-process one (summary.json, CSVs);
#   2. the reward service's link cut (`ip link set down`) for 10 s mid-run: its participant's lease
#      expires everywhere, the policy re-sends its reward request once the link is back, and the
#      experiment ends with the same result;
#   3. a worker partitioned away: worker 1's link down for 8 s mid-run; its lease expires, the
#      policy says so and re-assigns its episodes to worker 2, and whatever worker 1 sends once
#      it is back is a late result that changes nothing: the same result;
#   4. a lossy LAN: 20 % of the UDP packets into and out of the reward service's and the expert's
#      hosts dropped at random for the whole run (nftables in their namespaces, counted); reliable
#      DDS retransmits and the experiment ends with the same result.
# (tc netem delay is not tested: this machine's kernel has no sch_netem; nftables gives the loss.)
source "$(dirname "$0")/../integration/lib.sh" "$@"
source "$(dirname "$0")/netns_lib.sh"

make_lan reward policy expert w1 w2
# Every service uses its host's eth0, as a deployment that names its interface does.
export ARL_DDS_INTERFACES=eth0

CONFIG="$SRC/configs/five_link_pi.txtpb"
"$BIN/arl" experiment "$CONFIG" --out "$WORK/inproc" --no-progress > /dev/null || fail "in-process"

# experiment NAME: starts the five services, one per namespace, as experiment NAME (through
# `ip netns exec`, which execs: the recorded PID is the service's own).
experiment() {
  local e=$1
  local common=(--domain "$DOMAIN" --experiment "$e" "$CONFIG")
  start "$e-reward" "${ROOT[@]}" ip netns exec "$NS_reward" "$BIN/arl-reward" "${common[@]}"
  start "$e-expert" "${ROOT[@]}" ip netns exec "$NS_expert" "$BIN/arl-expert" programmed "${common[@]}"
  start "$e-w1" "${ROOT[@]}" ip netns exec "$NS_w1" "$BIN/arl-sim-worker" --domain "$DOMAIN" --experiment "$e" --worker-id "$e-w1"
  start "$e-w2" "${ROOT[@]}" ip netns exec "$NS_w2" "$BIN/arl-sim-worker" --domain "$DOMAIN" --experiment "$e" --worker-id "$e-w2"
  start "$e-policy" "${ROOT[@]}" ip netns exec "$NS_policy" "$BIN/arl-policy" "${common[@]}" --out "$WORK/$e" --min-workers 2 --no-progress
}
# finish NAME: waits for the policy of NAME, stops the other services, compares with in-process.
finish() {
  local e=$1 pid
  pid=$(eval echo "\$PID_${e//-/_}_policy")
  local deadline=$(( $(date +%s) + 240 ))
  while kill -0 "$pid" 2>/dev/null; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "$e: the policy did not finish"
    sleep 0.2
  done
  wait "$pid" || fail "$e: arl-policy failed"
  for s in reward expert w1 w2; do kill "$(eval echo "\$PID_${e//-/_}_$s")" 2>/dev/null || true; done
  same_summary "$WORK/inproc/summary.json" "$WORK/$e/summary.json"
  cmp "$WORK/inproc/seed-1.csv" "$WORK/$e/seed-1.csv" || fail "$e: seed-1.csv differs"
  cmp "$WORK/inproc/queries-1.csv" "$WORK/$e/queries-1.csv" || fail "$e: queries-1.csv differs"
}
# Mid-run: once worker 1 has executed rollouts for 0.2 s of CPU.
wait_busy() {
  local pid=$1 deadline=$(( $(date +%s) + 120 ))
  until awk -v hz="$(getconf CLK_TCK)" '{exit (($14 + $15) / hz >= 0.2) ? 0 : 1}' "/proc/$pid/stat" 2>/dev/null; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "worker $pid never got busy"
    kill -0 "$pid" 2>/dev/null || fail "worker $pid exited"
    sleep 0.05
  done
}

experiment plain
finish plain
echo "netns: 5 namespaces, result = in-process"

experiment cut
wait_busy "$PID_cut_w1"
in_ns sw ip link set "$PORT_reward" down
sleep 10
kill -0 "$PID_cut_policy" 2>/dev/null || fail "cut: the policy finished while the reward service was cut off"
in_ns sw ip link set "$PORT_reward" up
finish cut
echo "netns: the reward service's link down for 10 s mid-run, result = in-process"

experiment partition
wait_busy "$PID_partition_w1"
# Mid-run: the policy is still running when the link goes down (on a fast machine the rest of
# the run may end within the 8 s, on worker 2 alone: that is a partition too).
kill -0 "$PID_partition_policy" 2>/dev/null || fail "partition: the policy finished before the cut"
in_ns sw ip link set "$PORT_w1" down
sleep 8
in_ns sw ip link set "$PORT_w1" up
finish partition
grep -q "worker partition-w1 lost; re-assigning" "$WORK/partition-policy.log" ||
  { tail "$WORK/partition-policy.log"; fail "partition: the policy did not notice worker 1 leave"; }
echo "netns: worker 1 partitioned away for 8 s mid-run, its episodes re-assigned, result = in-process"

# lossy HOST PERCENT: drops PERCENT % of the UDP packets HOST receives and sends, counted.
lossy() {
  in_ns "$1" nft -f - <<NFT || fail "nft in $1"
table inet arl_loss {
  chain in { type filter hook input priority 0; udp dport 1-65535 numgen random mod 100 < $2 counter drop; }
  chain out { type filter hook output priority 0; udp dport 1-65535 numgen random mod 100 < $2 counter drop; }
}
NFT
}
dropped() { in_ns "$1" nft list table inet arl_loss | awk '/packets/ {for (i = 1; i < NF; i++) if ($i == "packets") n += $(i + 1)} END {print n + 0}'; }
lossy reward 20
lossy expert 20
experiment lossy
finish lossy
d_reward=$(dropped reward); d_expert=$(dropped expert)
[ "$d_reward" -gt 0 ] && [ "$d_expert" -gt 0 ] || fail "lossy: no packet was dropped (reward $d_reward, expert $d_expert)"
echo "netns: 20 % UDP loss at the reward service and the expert ($d_reward and $d_expert packets dropped), result = in-process"
