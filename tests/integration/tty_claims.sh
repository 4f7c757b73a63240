#!/usr/bin/env bash
# Claims in the terminal client: three experts rate in arl-expert tty (every experiment of the
# domain), driven through tmux, while two experiments each wait for a rating. Carol's terminal
# shows the oldest query; Dan's, started next (its client learns of Carol's claim only at start),
# shows the other one. When Carol rates hers, Dan keeps his and Carol is moved to her
# experiment's next query rather than to Dan's. Erin's, started when both pending queries are
# claimed, is shown one all the same and told who is looking at it, and told at once when that
# expert quits. Programmed experts then finish both experiments; Carol's rating is stored once,
# under her name.
# Usage: tty_claims.sh BIN SRC [PANES_DIR] (the captured panes are kept there).
source "$(dirname "$0")/lib.sh" "$@"
source "$(dirname "$0")/tty_lib.sh"
PANES=${3:-$WORK/panes}
rm -rf "$PANES"; mkdir -p "$PANES"
CFG="$SRC/configs/via1_budget10.txtpb"
SET='query { budget: 3 initial_ratings: 2 scale_min: 0 scale_max: 1000 } reward_model { signal_std: 0.1 }'
for E in claims-e1 claims-e2; do
  start reward-$E "$BIN/arl-reward" --domain $DOMAIN --experiment $E "$CFG" --set "$SET"
  start worker-$E "$BIN/arl-sim-worker" --domain $DOMAIN --worker-id $E-w1 --experiment $E
  start policy-$E "$BIN/arl-policy" --domain $DOMAIN --experiment $E "$CFG" --set "$SET" \
    --set 'total_rollouts: 60' --out "$WORK/$E" --no-progress
done
deadline=$(( $(date +%s) + 60 ))
until [ "$("$BIN/arl" status --domain $DOMAIN --wait 0.7 | grep -c ' 1 pending queries')" = 2 ]; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the two experiments did not both ask a query"
done
tty() { tty_session "$1" "$BIN/arl-expert tty --domain $DOMAIN --expert-id $1 2> $WORK/tty-$1.log"; }
# shown NAME: "EXPERIMENT QUERY_ID" of the query the terminal drew last.
shown() {
  pane_of "$1" | grep -o '== Query [0-9]* - episode [0-9]*, iteration [0-9]* - experiment [^ ]*' |
    tail -1 | sed 's/^== Query \([0-9]*\) .* experiment \(.*\)$/\2 \1/'
}
# settles NAME WANT SECONDS: waits until the terminal's last query is WANT and stays so for 1 s.
settles() {
  local deadline=$(( $(date +%s) + $3 )) since=""
  while [ "$(date +%s)" -lt "$deadline" ]; do
    if [ "$(shown "$1")" = "$2" ]; then
      [ -n "$since" ] || since=$(date +%s%N)
      [ $(( $(date +%s%N) - since )) -lt 1000000000 ] || return 0
    else
      since=""
    fi
    sleep 0.1
  done
  pane_of "$1"; fail "terminal $1 shows '$(shown "$1")', not '$2'"
}

tty carol
expect_in carol "== Query 1 - episode" 30
read -r CE _ <<< "$(shown carol)"
[ "$CE" = claims-e1 ] && DE=claims-e2 || DE=claims-e1
# Dan's client starts after Carol's claim was made: it is shown the other experiment's query.
tty dan
expect_in dan "== Query 1 - episode" 30
settles dan "$DE 1" 15
[ "$(shown carol)" = "$CE 1" ] || fail "Carol's query changed: $(shown carol)"
# Carol rates hers: Dan keeps his, and Carol is not moved onto Dan's (claimed) query but to her
# experiment's next one as soon as it is asked (told who has Dan's, if she saw it first).
send_to carol "500"; expect_in carol "Accepted: 500 stored for query 1"
settles carol "$CE 2" 20
[ "$(shown dan)" = "$DE 1" ] || fail "Dan's query changed when Carol rated hers: $(shown dan)"
if pane_of carol | grep -q "experiment $DE"; then
  pane_of carol | grep -qF "dan is looking at query 1 too (claimed first)." ||
    fail "Carol was shown Dan's query without being told he is looking at it"
fi
# Erin's: both pending queries are claimed, so she is shown one of them, and told whose it is.
# (Her client may learn of the queries and the claims in any order: the query shown settles.)
tty erin
expect_in erin "== Query " 30
deadline=$(( $(date +%s) + 20 )) last="" since=0
while :; do
  cur=$(shown erin)
  if [ "$cur" != "$last" ]; then last=$cur since=$(date +%s%N)
  elif [ $(( $(date +%s%N) - since )) -ge 2000000000 ]; then break; fi
  [ "$(date +%s)" -lt "$deadline" ] || { pane_of erin; fail "Erin's terminal does not settle on a query"; }
  sleep 0.1
done
read -r EE EQ <<< "$last"
[ "$EE" = "$CE" ] && { holder=carol; other=dan; } || { holder=dan; other=carol; }
told=$(pane_of erin | grep "too (claimed first)." | tail -1)
[ "$told" = "  $holder is looking at query $EQ too (claimed first)." ] ||
  { pane_of erin; fail "Erin, shown query $EQ of $EE, was told '$told'"; }
# The holder quits: the query is free at once (the lease would hold it 20 to 30 s more).
send_to $holder "q"
expect_in erin "$holder is no longer looking at query $EQ." 8
pane_of carol > "$PANES/carol-final.txt" 2>/dev/null || true
pane_of dan > "$PANES/dan-final.txt" 2>/dev/null || true
pane_of erin > "$PANES/erin-final.txt"
send_to $other "q"; send_to erin "q"
# Programmed experts finish both experiments.
for E in claims-e1 claims-e2; do
  start expert-$E "$BIN/arl-expert" programmed --domain $DOMAIN --experiment $E "$CFG" --set "$SET"
done
policies_done_once claims-e1 claims-e2
awk -F, 'NR == 2 && $3 == 500 && $5 == "carol" && $6 == "tty" { ok = 1 } END { exit !ok }' \
  "$WORK/$CE/queries-1.csv" || { cat "$WORK/$CE/queries-1.csv"; fail "Carol's 500 is not the first rating of $CE"; }
echo "tty_claims: passed (carol on $CE, dan on $DE, erin shown $holder's; panes in $PANES)"
