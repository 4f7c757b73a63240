#!/usr/bin/env bash
# Per-iteration diagnostics (issue 17): `arl experiment` writes diagnostics-K.csv per seed (the
# query loop's stop reason and last nomination, the hyperparameters against the outcome spread,
# mu's range and rank correlation, eta, KL, effective samples), consistent with seed-K.csv; `arl
# plot --diagnostics DIR` draws one seed of it as an SVG next to curves.svg. A vanilla run has
# none, and says so.
# Usage: diagnostics_plot.sh BIN SRC [OUT_DIR] (the SVGs are kept there).
source "$(dirname "$0")/lib.sh" "$@"
OUT=${3:-$WORK/plots}
mkdir -p "$OUT"
RUN="$OUT/via1"
"$BIN/arl" experiment "$SRC/configs/via1_budget10.txtpb" --seeds 2 --set 'total_rollouts: 200' \
  --out "$RUN" --no-progress > "$WORK/experiment.log" 2>&1 || fail "arl experiment failed"
for K in 1 2; do
  [ -f "$RUN/diagnostics-$K.csv" ] || fail "no diagnostics-$K.csv"
done
python3 - "$RUN" <<'PY' || fail "diagnostics-K.csv disagrees with the run"
import csv, math, sys
run = sys.argv[1]
for k in (1, 2):
    d = list(csv.DictReader(open(f"{run}/diagnostics-{k}.csv")))
    s = list(csv.DictReader(open(f"{run}/seed-{k}.csv")))
    q = list(csv.DictReader(open(f"{run}/queries-{k}.csv")))
    assert len(d) == len(s) == 10, (len(d), len(s))
    asked = 0
    for i, (a, b) in enumerate(zip(d, s)):
        assert int(a["iteration"]) == int(b["iteration"]) == i
        assert a["queries"] == b["queries"], (i, a["queries"], b["queries"])
        assert a["eta"] == b["eta"] and a["sample_kl"] == b["sample_kl"]
        asked += int(a["asked"])
        assert int(a["queries"]) == asked, (i, a["queries"], asked)
        assert sum(1 for r in q if int(r["iteration"]) == i) == int(a["asked"])
        assert a["stop"] in ("rated_argmax", "threshold", "budget", "exhausted"), a["stop"]
        for c in ("signal_std", "length_scale", "noise_std", "outcome_spread", "mu_range",
                  "effective_samples"):
            v = float(a[c])
            assert math.isfinite(v) and v >= 0, (c, v)
        assert 1 <= float(a["effective_samples"]) <= 20 * 5
        r = float(a["rank_correlation"])
        assert math.isnan(r) or -1 <= r <= 1, r
    # A budget of 10: once spent, every loop stops on it.
    if int(d[-1]["queries"]) == 10:
        spent = next(i for i, a in enumerate(d) if int(a["queries"]) == 10)
        assert all(a["stop"] == "budget" for a in d[spent + 1:]), [a["stop"] for a in d]
    # After the warm start mu orders the first iteration's spread-out samples by their distance
    # to the via point. (Later, as they contract, it may not: that is the stall the columns show.)
    assert float(d[0]["rank_correlation"]) > 0.5, d[0]["rank_correlation"]
print("diagnostics-K.csv: consistent")
PY

"$BIN/arl" plot --diagnostics "$RUN" > "$WORK/plot.log" 2>&1 || fail "arl plot --diagnostics failed"
SVG="$RUN/diagnostics.svg"
grep -qx "$SVG" "$WORK/plot.log" || fail "arl plot did not name $SVG"
python3 -c "import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])" "$SVG" ||
  fail "diagnostics.svg is not well-formed XML"
for text in "seed 1" "length scale" "outcome spread" "mu range (iteration)" "noise std" \
  "Spearman(mu, truth)" "sigma(o+)/sqrt(beta)" ">lambda<" "REPS eta" "effective samples" \
  "rated_argmax" "threshold" "budget"; do
  grep -qF -- "$text" "$SVG" || fail "diagnostics.svg lacks '$text'"
done
# One cell of the stop strip per iteration, each naming its reason.
[ "$(grep -o '<title>iteration [0-9]*: [a-z_]*</title>' "$SVG" | wc -l)" -eq 10 ] ||
  fail "diagnostics.svg: not one stop cell per iteration"
[ "$(grep -c '<polyline' "$SVG")" -ge 8 ] || fail "diagnostics.svg: too few lines drawn"

grep -qF "u(o+) (rule)" "$SVG" && fail "a PI run's plot drew a rule's value"

# A rule on the policy update: its value against its threshold, and no lambda line (lambda plays
# no part in its loop).
"$BIN/arl" experiment "$SRC/configs/via1_budget10.txtpb" --seeds 1 --set 'total_rollouts: 200' \
  --set 'acquisition: WEIGHT_UNCERTAINTY query { weight_threshold: 0.04 }' --out "$WORK/wu" \
  --no-progress > "$WORK/wu.log" 2>&1 || fail "arl experiment (WEIGHT_UNCERTAINTY) failed"
"$BIN/arl" plot --diagnostics "$WORK/wu" > "$WORK/plotwu.log" 2>&1 || fail "arl plot of the rule's run failed"
for text in "u(o+) (rule)" "settled"; do
  grep -qF -- "$text" "$WORK/wu/diagnostics.svg" || fail "the rule's diagnostics.svg lacks '$text'"
done
grep -qF ">lambda<" "$WORK/wu/diagnostics.svg" && fail "the rule's diagnostics.svg drew lambda"
# The line is the run's own threshold, not the default 0.05.
grep -qF ">threshold 0.04<" "$WORK/wu/diagnostics.svg" || fail "the rule's threshold line is not the run's (0.04)"

"$BIN/arl" plot --diagnostics "$RUN" --seed 2 > "$WORK/plot2.log" 2>&1 || fail "--seed 2 failed"
grep -qF "seed 2" "$RUN/diagnostics-2.svg" || fail "diagnostics-2.svg is not seed 2's"
if "$BIN/arl" plot --diagnostics "$RUN" --seed 9 > "$WORK/plot9.log" 2>&1; then
  fail "a seed that did not run was plotted"
fi
grep -qF "no diagnostics for seed 9 (seeds: 1, 2)" "$WORK/plot9.log" || fail "unclear error: $(cat "$WORK/plot9.log")"

"$BIN/arl" experiment "$SRC/configs/via1_budget10.txtpb" --set 'total_rollouts: 40 acquisition: VANILLA' \
  --out "$WORK/vanilla" --no-progress > "$WORK/vanilla.log" 2>&1 || fail "vanilla run failed"
ls "$WORK/vanilla" | grep -q '^diagnostics-' && fail "a vanilla run wrote diagnostics"
if "$BIN/arl" plot --diagnostics "$WORK/vanilla" > "$WORK/plotv.log" 2>&1; then
  fail "a vanilla run was plotted"
fi
grep -qF "no diagnostics-K.csv (a vanilla run has none" "$WORK/plotv.log" || fail "unclear error: $(cat "$WORK/plotv.log")"
echo "diagnostics_plot: passed"
