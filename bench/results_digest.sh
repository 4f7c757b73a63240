#!/usr/bin/env bash
# Did a change move any figure? Runs every shipped config (configs/*.txtpb) in-process and reduces
# each experiment to one line: its final reward, its query count and a digest of everything a
# restructuring must leave identical: seed-K.csv, queries-K.csv, labels-K.csv, grasp.json and
# summary.json but its wall time. Compared against a committed list, a line that differs names
# the config, with the expected and the measured reward and queries.
# Usage: bench/results_digest.sh BUILD_DIR print|check|write LIST [SEEDS=1]
#   check LIST: exit 1 if any config's line differs from LIST, or LIST and configs/ disagree
#   write LIST: (re)writes LIST, after a change that moves figures on purpose (say so in RESULTS)
# ARL_BENCH_SET (e.g. 'total_rollouts: 20', the short list of ctest) is recorded in LIST's header
# and must match it on check.
source "$(dirname "$0")/lib.sh" "${1:-build}"
mode=${2:-print}
list=${3:-}
seeds=${4:-1}
case "$mode" in
  print) ;;
  check | write) [ -n "$list" ] || bench_fail "$mode needs a LIST file" ;;
  *) bench_fail "mode '$mode': use print, check or write" ;;
esac
header="# seeds: $seeds; set: ${ARL_BENCH_SET:-none}"
out=$WORK/runs
mkdir -p "$out"
: > "$WORK/lines"
for cfg in "$SRC"/configs/*.txtpb; do
  name=$(basename "$cfg" .txtpb)
  shipped_config_sets "$name" "$out"
  checked "$name" "$BIN/arl" experiment "$cfg" "${SETS[@]}" "${SHIPPED_SETS[@]}" --seeds "$seeds" \
    --out "$out/$name" --no-progress
  checked "digest-$name" python3 - "$out/$name" << 'PY'
import hashlib, json, pathlib, sys
d = pathlib.Path(sys.argv[1])
h = hashlib.sha256()
files = sorted(p for pattern in ("seed-*.csv", "queries-*.csv", "labels-*.csv", "grasp.json")
               for p in d.glob(pattern))
if not any(p.name.startswith("seed-") for p in files):
    sys.exit(f"{d}: no seed-K.csv")
for p in files:
    h.update(p.name.encode() + b"\0" + p.read_bytes() + b"\0")
summary = json.loads((d / "summary.json").read_text())
summary.pop("wall_seconds", None)
h.update(json.dumps(summary, sort_keys=True).encode())
print(f"{d.name} final={summary['final_reward']['mean']:.6f} "
      f"queries={summary['queries']['median']:g} sha256={h.hexdigest()[:24]}")
PY
  cat "$LAST_LOG" | tee -a "$WORK/lines"
done
case "$mode" in
  write)
    { echo "$header"; cat "$WORK/lines"; } > "$list"
    echo "wrote $(wc -l < "$WORK/lines") configs to $list"
    ;;
  check)
    expect_file "$list"
    [ "$(head -n 1 "$list")" = "$header" ] ||
      bench_fail "$list was written with '$(head -n 1 "$list")', this run is '$header'"
    if ! diff <(tail -n +2 "$list") "$WORK/lines" > "$WORK/diff"; then
      cat "$WORK/diff" >&2
      bench_fail "results moved against $list (< expected, > measured)"
    fi
    echo "all $(wc -l < "$WORK/lines") shipped configs identical to $list"
    ;;
esac
