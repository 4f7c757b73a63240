#!/usr/bin/env bash
# One room per task (docs/ADDING_A_TASK.md): outside its folder under sim/, nothing names a task.
# For every task folder sim/<task>/ (one with a <task>.proto), services/, clients/ and hardware/
# must not include its headers, test its config field (has_<field>(), .<field>()) or switch on
# its name in the page (kind === "<field>"). The field names are read from idl/arl.proto's oneof.
# Usage: task_rooms.sh SRC
set -euo pipefail
src=${1:?usage: task_rooms.sh SRC}
cd "$src"
fields=$(sed -n '/oneof task {/,/}/p' idl/arl.proto | sed -n 's/^ *[A-Za-z]*Config \([a-z_]*\) = [0-9]*;.*/\1/p')
[ -n "$fields" ] || { echo "task_rooms: no task fields found in idl/arl.proto's oneof"; exit 1; }
folders=$(for p in sim/*/*.proto; do dirname "$p"; done | sort -u)
[ -n "$folders" ] || { echo "task_rooms: no task folders under sim/"; exit 1; }
status=0
report() {  # report WHAT PATTERN
  local hits
  hits=$(grep -rnE "$2" services clients hardware || true)
  if [ -n "$hits" ]; then
    echo "task_rooms: $1 outside its folder:"
    echo "$hits"
    status=1
  fi
}
for f in $fields; do
  report "task field '$f'" "has_${f}\(|\.${f}\(\)|mutable_${f}\(|kind === \"${f}\"|case pb::TaskConfig::k"
done
for d in $folders; do
  report "the headers of $d" "#include \"${d}/"
done
[ $status -eq 0 ] && echo "task_rooms: $(echo $fields | wc -w) task fields and $(echo $folders | wc -w) folders, none named in services/, clients/, hardware/"
exit $status
