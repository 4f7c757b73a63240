#!/usr/bin/env python3
"""Prints the markdown table of docs/RESULTS.md from the summary.json files of a results dir."""
import json
import pathlib
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "results/paper")
print("| config | task | AF | seeds | rollouts | final true reward (mean ± std) | queries median / mean / max | wall s | wall×jobs / ODE time |")
print("|---|---|---|---|---|---|---|---|---|")
for summary in sorted(root.glob("*/summary.json")):
    s = json.loads(summary.read_text())
    timing = json.loads((summary.parent / "timing.json").read_text())
    r, q = s["final_reward"], s["queries"]
    print(f"| {summary.parent.name} | {s['task']} | {s['acquisition']} | {s['seeds']} | {s['rollouts']} "
          f"| {r['mean']:.1f} ± {r['std']:.1f} | {q['median']:g} / {q['mean']:.1f} / {q['max']:g} "
          f"| {s['wall_seconds']:.1f} | {timing['wall_over_simulation_per_core']:.3f} |")
