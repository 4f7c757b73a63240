#!/usr/bin/env bash
# The rating page draws the grasping task: a grasp experiment over DDS (arl-reward, arl-policy,
# an ODE worker running the hand) asks its first query of arl-expert web, and headless Chromium
# (web_grasp_test.py) checks the drawing of the hand, the box and the fingertip forces against
# the query's frames, then rates it; the reward service stores the rating under the expert's id.
# Usage: web_grasp.sh BIN SRC [SHOTS_DIR] (screenshots of every step are kept there).
source "$(dirname "$0")/lib.sh" "$@"
SHOTS=${3:-$WORK/shots}
rm -rf "$SHOTS"
web_first_query "$SRC/configs/grasp_box.txtpb" 'total_rollouts: 15 query { budget: 1 initial_ratings: 1 }' web-grasp gina \
  "$SRC/tests/integration/web_grasp_test.py" "$SHOTS"
echo "web_grasp: passed (screenshots in $SHOTS)"
