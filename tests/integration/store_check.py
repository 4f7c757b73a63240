#!/usr/bin/env python3
"""Checks an experiment store against the run's queries CSV: every rating the model used is in
the store exactly once, with its value, and the store holds no rating the model did not use.
Usage: store_check.py STORE_FILE QUERIES_CSV [ACKNOWLEDGED]; prints one summary line."""
import csv
import sqlite3
import sys

store, queries = sys.argv[1], sys.argv[2]
acked = int(sys.argv[3]) if len(sys.argv) > 3 and sys.argv[3] != "" else None
db = sqlite3.connect(f"file:{store}?mode=ro", uri=True)
rows = db.execute(
    "SELECT q.episode_id, r.rating, r.query_id FROM ratings r JOIN queries q USING (query_id) "
    "WHERE r.kind = 'rating' ORDER BY r.rating_id").fetchall()
used = [(int(r["episode"]), float(r["rating"])) for r in csv.DictReader(open(queries))]
errors = []
per_query = {}
for _, _, q in rows:
    per_query[q] = per_query.get(q, 0) + 1
errors += [f"query {q} has {n} ratings" for q, n in per_query.items() if n != 1]
stored = {}
for e, v, _ in rows:
    if e in stored:
        errors.append(f"episode {e} rated twice in the store")
    stored[e] = v
for e, v in used:
    if e not in stored:
        errors.append(f"episode {e}: the model used rating {v}, the store has none")
    elif abs(stored[e] - v) > 1e-6 * max(1.0, abs(v)):
        errors.append(f"episode {e}: used {v}, stored {stored[e]}")
extra = set(stored) - {e for e, _ in used}
errors += [f"episode {e}: stored but not used by the model" for e in sorted(extra)]
if acked is not None and acked > len(rows):
    errors.append(f"{acked} ratings acknowledged but only {len(rows)} stored")
print(f"ratings: used {len(used)}, stored {len(rows)}, acknowledged "
      f"{'?' if acked is None else acked}" + ("" if not errors else "; " + "; ".join(errors)))
sys.exit(1 if errors else 0)
