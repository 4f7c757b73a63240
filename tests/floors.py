#!/usr/bin/env python3
"""The floors of docs/DESIGN.md "Layout": every #include of ARL's own C++ runs to a room on its own
floor or below, and no task folder includes another task's. Prints each include that runs up.
Usage: floors.py SRC"""
import pathlib
import re
import sys

src = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
TASKS = sorted(p.parent.name for p in src.glob("sim/*/*.proto"))

# (floor, name, predicate on a repository path), the first match wins.
ROOMS = [
    (6, "shells", lambda p: re.match(r"services/(reward_model|policy_search)/service/|sim/worker/|hardware/|clients/", p)),
    (5, "wiring", lambda p: p.startswith("services/wiring/")),
    (4, "ground floor of the shells", lambda p: re.match(r"services/(common|store)/", p)),
    (3, "tasks", lambda p: p.split("/")[0] == "sim" and (p.split("/")[1] in TASKS or p.startswith("sim/task_registry"))),
    (2, "contract", lambda p: p.startswith("sim/task_kind") or p.startswith("services/experiment/")),
    (1, "core", lambda p: re.match(r"sim/[a-z_]+\.(h|cc)$|services/(reward_model|policy_search)/", p)),
]


def room(path):
    for floor, name, match in ROOMS:
        if match(path):
            return floor, name
    return None


def task_of(path):
    parts = path.split("/")
    return parts[1] if parts[0] == "sim" and len(parts) > 2 and parts[1] in TASKS else None


bad = []
checked = 0
for f in sorted(list(src.glob("services/**/*.[ch]*")) + list(src.glob("sim/**/*.[ch]*")) +
                list(src.glob("hardware/**/*.[ch]*")) + list(src.glob("clients/**/*.[ch]*"))):
    if f.suffix not in (".h", ".cc"):
        continue
    rel = f.relative_to(src).as_posix()
    here = room(rel)
    if here is None:
        bad.append(f"{rel}: in no room of the floors (tests/floors.py ROOMS)")
        continue
    for n, line in enumerate(f.read_text().splitlines(), 1):
        m = re.match(r'#include "([^"]+/[^"]+)"', line)
        if not m or not (src / m.group(1)).exists():
            continue  # generated (arl.h, arl.pb.h, sim/<task>/<task>.pb.h) or a library's
        there = room(m.group(1))
        checked += 1
        if there is None or there[0] > here[0]:
            bad.append(f"{rel}:{n}: includes {m.group(1)} ({there[1] if there else '?'}, floor {there[0] if there else '?'}) "
                       f"from {here[1]}, floor {here[0]}")
        elif task_of(rel) and task_of(m.group(1)) and task_of(rel) != task_of(m.group(1)):
            bad.append(f"{rel}:{n}: the task {task_of(rel)} includes the task {task_of(m.group(1))}")
if bad:
    print("floors: includes that run up:\n" + "\n".join(bad))
    sys.exit(1)
print(f"floors: {checked} includes, none runs up; {len(TASKS)} task folders, none includes another")
