#!/usr/bin/env python3
"""Prints the held-out table of docs/RESULTS.md from bench/heldout.sh's output folder: each
variant with the default recipe next to its vanilla run, and the floors of issues 7 and 16."""
import json
import pathlib
import statistics
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "results/heldout")


def load(name):
    path = root / name / "summary.json"
    if not path.exists():
        return None
    s = json.loads(path.read_text())
    finals = [p["final_reward"] for p in s["per_seed"]]
    return {"mean": s["final_reward"]["mean"], "std": s["final_reward"]["std"],
            "min": min(finals), "q_median": s["queries"]["median"], "seeds": s["seeds"]}


missing = []


def pair(*names):
    """The summaries of NAMES, all of them, or None (the missing ones are reported at the end)."""
    loaded = [load(n) for n in names]
    missing.extend(n for n, r in zip(names, loaded) if r is None)
    return loaded if all(loaded) else None


names = sorted({p.parent.name.split(".")[0] for p in root.glob("*/summary.json")})
five = [n for n in names if n.startswith("five_link")]
via = [n for n in names if n.startswith("via")]
throw = [n for n in names if n.startswith("throw")]

def beside_vanilla(title, names, floor_words, ok):
    """A table of each variant's default recipe next to its vanilla run; ok(a, v) is its floor."""
    print(f"| {title} | seeds | ARL-PI (mean ± std, worst seed) | queries median | vanilla | ARL − vanilla | floor: {floor_words} |")
    print("|---|---|---|---|---|---|---|")
    for n in names:
        runs = pair(n, n + ".vanilla")
        if not runs:
            continue
        a, v = runs
        print(f"| {n} | {a['seeds']} | {a['mean']:.1f} ± {a['std']:.1f} (worst {a['min']:.1f}) | {a['q_median']:g} "
              f"| {v['mean']:.1f} ± {v['std']:.1f} | {a['mean'] - v['mean']:+.1f} | {'met' if ok(a, v) else 'NOT met'} |")


if five:
    beside_vanilla("five-link variant", five, "≥ 970, within 15 of vanilla",
                   lambda a, v: a["mean"] >= 970 and a["mean"] >= v["mean"] - 15)
    qs = [load(n)["q_median"] for n in five if load(n)]
    print(f"\nMedian of the per-variant query medians: {statistics.median(qs):g} (floor ≤ 60).\n")

if via:
    print("| via-point variant | seeds | budget 5 (mean ± std, worst) | budget 10 (mean ± std, worst) | vanilla (mean ± std, worst) | floor: ≥ vanilla, no seed < 950 |")
    print("|---|---|---|---|---|---|")
    for n in via:
        runs = pair(n + ".b5", n + ".b10", n + ".vanilla")
        if not runs:
            continue
        b5, b10, v = runs
        verdict = []
        for label, r in (("b5", b5), ("b10", b10)):
            ok = r["mean"] >= v["mean"] and r["min"] >= 950
            verdict.append(f"{label} {'met' if ok else 'NOT met'}")
        print(f"| {n} | {b5['seeds']} | {b5['mean']:.1f} ± {b5['std']:.1f} ({b5['min']:.1f}) "
              f"| {b10['mean']:.1f} ± {b10['std']:.1f} ({b10['min']:.1f}) "
              f"| {v['mean']:.1f} ± {v['std']:.1f} ({v['min']:.1f}) | {', '.join(verdict)} |")

if throw:
    beside_vanilla("throw variant", throw, "within 15 of vanilla, queries median ≤ 60",
                   lambda a, v: a["mean"] >= v["mean"] - 15 and a["q_median"] <= 60)
    print()

if missing:
    sys.exit(f"{root}: no summary.json for {', '.join(missing)}: the table is incomplete")
if not five and not via and not throw:
    sys.exit(f"{root}: no results at all")
