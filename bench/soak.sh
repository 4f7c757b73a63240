#!/usr/bin/env bash
# Issue 21, item 7: a soak. For HOURS, back-to-back `arl run --workers 0 --expert none` runs (each
# a new experiment id, its own reward and policy services) are served by long-lived processes: a
# pool of two arl-sim-workers and one programmed expert rating every experiment. Every INTERVAL
# seconds the resident memory and the open file descriptors of each long-lived process are
# sampled to OUT/soak.csv; at the end the script prints, per process, the first and last hour's
# medians and the least-squares slope per hour, draws OUT/soak.svg, and exits 1 if a run failed
# or a result differed from the first run of its seed.
#
# Usage: [SOAK_DOMAIN=D] bench/soak.sh BUILD_DIR HOURS OUT_DIR [INTERVAL_SECONDS]
source "$(dirname "$0")/lib.sh" "$1"
HOURS=${2:?hours}
OUT=${3:?out dir}
INTERVAL=${4:-30}
CONFIG=$SRC/configs/via1_budget10.txtpb
mkdir -p "$OUT"
# SOAK_DOMAIN: its own domain, e.g. 231, above every test's (at most 229), to soak beside them.
DOMAIN=${SOAK_DOMAIN:-$(( 40 + RANDOM % 150 ))}
declare -A pid_of
for w in 1 2; do
  background "worker-$w" "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id "soak-w$w"
  pid_of[worker-$w]=$LAST_PID
done
background expert "$BIN/arl-expert" programmed --domain $DOMAIN --any-experiment "$CONFIG" "${SETS[@]}"
pid_of[expert]=$LAST_PID
echo "t_seconds,runs,process,rss_kb,fds" > "$OUT/soak.csv"
sample() {
  local t=$1 runs=$2 name pid rss fds
  for name in "${!pid_of[@]}"; do
    pid=${pid_of[$name]}
    kill -0 "$pid" 2> /dev/null || bench_fail "$name (pid $pid) died during the soak"
    rss=$(sed -n 's/^VmRSS:[[:space:]]*\([0-9]*\) kB/\1/p' "/proc/$pid/status")
    fds=$(ls "/proc/$pid/fd" | wc -l)
    echo "$t,$runs,$name,$rss,$fds" >> "$OUT/soak.csv"
  done
}
start=$(date +%s)
end=$(( start + $(awk -v h="$HOURS" 'BEGIN { printf "%d", h * 3600 }') ))
runs=0 next_sample=$start
while [ "$(date +%s)" -lt "$end" ]; do
  seed=$(( runs % 5 + 1 ))
  dir="$WORK/run"
  rm -rf "$dir"
  _bench_log "run"  # one log, overwritten: the soak's disk use stays flat too
  rc=0
  timeout 600 "$BIN/arl" run "$CONFIG" "${SETS[@]}" --set "seed: $seed" --domain $DOMAIN \
    --experiment "soak-$runs" --workers 0 --expert none --out "$dir" --no-progress \
    > "$WORK/run.log" 2>&1 || rc=$?
  [ "$rc" = 0 ] || { tail -20 "$WORK/run.log" >&2; bench_fail "run $runs exited $rc"; }
  if [ -d "$WORK/first-$seed" ]; then
    same_results "$WORK/first-$seed" "$dir"
  else
    cp -r "$dir" "$WORK/first-$seed"
  fi
  runs=$((runs + 1))
  now=$(date +%s)
  if [ "$now" -ge "$next_sample" ]; then
    sample $(( now - start )) $runs
    next_sample=$(( now + INTERVAL ))
  fi
done
sample $(( $(date +%s) - start )) $runs
echo "soak: $runs runs in $(( $(date +%s) - start )) s, every result equal to the first of its seed"
python3 - "$OUT/soak.csv" "$OUT/soak.svg" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
procs = sorted({r["process"] for r in rows})
T = max(float(r["t_seconds"]) for r in rows) or 1.0
def slope(xs, ys):
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    d = sum((x - mx) ** 2 for x in xs)
    return 0.0 if d == 0 else sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / d
for p in procs:
    pr = [r for r in rows if r["process"] == p]
    t = [float(r["t_seconds"]) / 3600 for r in pr]
    for k, unit in (("rss_kb", "kB"), ("fds", "fds")):
        v = [float(r[k]) for r in pr]
        first = [x for x, h in zip(v, t) if h <= min(1.0, t[-1] / 2)]
        last = [x for x, h in zip(v, t) if h >= t[-1] - min(1.0, t[-1] / 2)]
        print(f"soak: {p} {k}: first {statistics.median(first):.0f}, last {statistics.median(last):.0f} {unit} "
              f"(median of each end), slope {slope(t, v):+.1f} {unit}/h over {len(v)} samples")
# One panel per quantity: each process a line over time.
W, H, M = 760, 260, 50
colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"]
svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{2 * H}" font-family="sans-serif" font-size="12">',
       f'<rect width="{W}" height="{2 * H}" fill="white"/>']
for i, (k, label) in enumerate((("rss_kb", "resident memory (MB)"), ("fds", "open file descriptors"))):
    y0 = i * H
    vals = [float(r[k]) / (1024 if k == "rss_kb" else 1) for r in rows]
    lo, hi = 0.0, max(vals) * 1.15 or 1.0
    X = lambda s: M + (W - 2 * M) * s / T
    Y = lambda v: y0 + H - M + (-(H - 2 * M) * (v - lo) / (hi - lo))
    svg.append(f'<text x="{M}" y="{y0 + 20}">{label} of the long-lived processes, {T / 3600:.2f} h soak</text>')
    svg.append(f'<line x1="{M}" y1="{Y(lo)}" x2="{W - M}" y2="{Y(lo)}" stroke="black"/>')
    svg.append(f'<line x1="{M}" y1="{Y(lo)}" x2="{M}" y2="{Y(hi)}" stroke="black"/>')
    for f in (0.0, 0.5, 1.0):
        v = lo + f * (hi - lo)
        svg.append(f'<text x="{M - 6}" y="{Y(v) + 4}" text-anchor="end">{v:.0f}</text>')
    for f in (0.0, 0.5, 1.0):
        svg.append(f'<text x="{X(f * T)}" y="{Y(lo) + 16}" text-anchor="middle">{f * T / 3600:.2f} h</text>')
    for j, p in enumerate(procs):
        pts = " ".join(f"{X(float(r['t_seconds'])):.1f},{Y(float(r[k]) / (1024 if k == 'rss_kb' else 1)):.1f}"
                       for r in rows if r["process"] == p)
        c = colours[j % len(colours)]
        svg.append(f'<polyline fill="none" stroke="{c}" stroke-width="1.5" points="{pts}"/>')
        svg.append(f'<text x="{W - M - 120}" y="{y0 + 40 + 14 * j}" fill="{c}">{p}</text>')
svg.append("</svg>")
open(sys.argv[2], "w").write("\n".join(svg))
PY
