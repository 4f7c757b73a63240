#!/usr/bin/env bash
# The rating page draws the throwing task from its generic scene alone: a throw experiment over
# DDS (arl-reward, arl-policy, an ODE worker running the arm) asks its first query of arl-expert
# web, and headless Chromium (web_throw_test.py) checks the drawing of the arm, the ball's flight,
# the basket and the ground against the query's frames, then rates it; the reward service stores
# the rating under the expert's id.
# Usage: web_throw.sh BIN SRC [SHOTS_DIR] (screenshots of every step are kept there).
source "$(dirname "$0")/lib.sh" "$@"
SHOTS=${3:-$WORK/shots}
rm -rf "$SHOTS"
web_first_query "$SRC/configs/throw_pi.txtpb" 'total_rollouts: 20 query { budget: 1 initial_ratings: 1 }' web-throw tara \
  "$SRC/tests/integration/web_throw_test.py" "$SHOTS"
echo "web_throw: passed (screenshots in $SHOTS)"
