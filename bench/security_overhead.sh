#!/usr/bin/env bash
# What DDS Security costs (issue 11), in one run on this machine: `arl run` and
# `arl run --secure` of the same config (default: five-link PI, one seed), interleaved, and the
# dispatch cost per rollout with and without security (dds_dispatch_bench). The secure runs use
# one PKI made beforehand (--security), so openssl's start-up is timed separately.
# Usage: bench/security_overhead.sh [BUILD_DIR] [CONFIG] [REPEATS] [ROUNDS]
set -euo pipefail
build=${1:-build}
cfg=${2:-configs/five_link_pi.txtpb}
repeats=${3:-5}
rounds=${4:-500}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
t() { local s=$(date +%s.%N); "$@" > /dev/null 2>&1; echo "$(date +%s.%N) - $s" | bc; }
med() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
wall() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['wall_seconds'])" "$1"; }
pki_s=$(t "$build/bin/arl-make-pki" "$out/pki" reward policy worker-1 expert-programmed)
plain=(); secure=(); plain_x=(); secure_x=()
for i in $(seq "$repeats"); do
  rm -rf "$out/p" "$out/s"
  plain+=("$(t "$build/bin/arl" run "$cfg" --out "$out/p" --no-progress --domain 63)")
  plain_x+=("$(wall "$out/p/summary.json")")
  secure+=("$(t "$build/bin/arl" run "$cfg" --out "$out/s" --no-progress --domain 64 \
    --security "$out/pki")")
  secure_x+=("$(wall "$out/s/summary.json")")
  cmp -s <(grep -v wall_seconds "$out/p/summary.json") <(grep -v wall_seconds "$out/s/summary.json") ||
    { echo "the secure run's summary differs from the plain one" >&2; exit 1; }
done
a=$(med "${plain[@]}"); b=$(med "${secure[@]}")
ax=$(med "${plain_x[@]}"); bx=$(med "${secure_x[@]}")
echo "config $cfg, median of $repeats interleaved pairs (summaries identical)"
echo "samples, whole arl run (s): plain  ${plain[*]}"
echo "                            secure ${secure[*]}"
echo "samples, experiment wall_seconds: plain ${plain_x[*]}"
echo "                                  secure ${secure_x[*]}"
echo "arl run:          $a s   arl run --security: $b s   ratio $(echo "scale=3; $b / $a" | bc)"
echo "wall_seconds:     $ax s   secure: $bx s   ratio $(echo "scale=3; $bx / $ax" | bc)"
echo "make-pki (4 identities): $pki_s s"
echo "dispatch, plain:  $("$build/bin/dds_dispatch_bench" "$rounds")"
echo "dispatch, secure: $("$build/bin/dds_dispatch_bench" "$rounds" "$out/pki")"
