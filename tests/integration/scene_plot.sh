#!/usr/bin/env bash
# `arl plot --scene` draws any task from its scene alone (sim/scene.h, clients/arl/scene_svg.h):
# for each shipped task family (five-link, via points, grasping) the SVG has the task's title,
# its axes, its robot as chains fading over the frames, its tracks, its markers or objects with
# their labels and its outcome's names. Throwing has no config nor registered kind yet.
# Usage: scene_plot.sh BIN SRC [OUT_DIR] (the SVGs are kept there).
source "$(dirname "$0")/lib.sh" "$@"
OUT=${3:-$WORK/scenes}
mkdir -p "$OUT"

# plot NAME CONFIG [--set FRAGMENT]: writes $OUT/NAME.svg and checks it is a whole SVG.
plot() {
  local name=$1; shift
  "$BIN/arl" plot --scene "$@" --out "$OUT/$name.svg" > "$WORK/$name.log" 2>&1 ||
    { cat "$WORK/$name.log"; fail "arl plot --scene $* failed"; }
  grep -q "^</svg>" "$OUT/$name.svg" || fail "$name.svg is not a whole SVG"
  python3 -c "import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])" "$OUT/$name.svg" ||
    fail "$name.svg is not well-formed XML"
}
# has NAME TEXT...: every TEXT is in NAME.svg.
has() {
  local name=$1; shift
  for text in "$@"; do
    grep -qF -- "$text" "$OUT/$name.svg" || fail "$name.svg lacks '$text'"
  done
}
# count NAME CLASS: the number of elements of that class.
count() { grep -o "class='$2'" "$OUT/$1.svg" | wc -l; }

plot five_link "$SRC/configs/five_link_pi.txtpb"
has five_link "five-link arm" "x (m)" "y (m)" "via point (t = 0.5 s)" ">goal<" "joint 5 (rad) = "
[ "$(count five_link chain)" -eq 10 ] || fail "five-link: $(count five_link chain) arm poses, not 10"
[ "$(count five_link track)" -eq 1 ] || fail "five-link: no end-effector path"
# The arm fades from light (early frames) to dark (the last).
grep -o "class='chain'[^>]*opacity='[0-9.]*'" "$OUT/five_link.svg" | head -1 | grep -q "opacity='0.12'" ||
  fail "five-link: the first pose is not the faintest"

plot via "$SRC/configs/via2_budget10.txtpb"
has via "via-point task" "via point 1 (t = 0.3 s)" "via point 2 (t = 0.7 s)" ">start<" ">goal<" \
  "distance 2 = "
[ "$(count via marker)" -ge 5 ] || fail "via: $(count via marker) markers"

plot grasp "$SRC/configs/grasp_box.txtpb"
has grasp "grasping" "y (m)" "z (m)" "thumb force (N) = " "phases: closing (0 s)" "holding" "lift 10 cm"
[ "$(count grasp chain)" -eq 30 ] || fail "grasp: $(count grasp chain) finger poses, not 3 x 10"
[ "$(count grasp force)" -eq 3 ] || fail "grasp: $(count grasp force) fingertip forces"
[ "$(count grasp object)" -ge 4 ] || fail "grasp: $(count grasp object) objects drawn"

plot pestle "$SRC/configs/grasp_pestle_transfer.txtpb"
has pestle "<circle" "rotation (10°)"

# A fragment changes what is drawn: a five-link arm of three links.
plot three_links "$SRC/configs/five_link_pi.txtpb" --set 'task { five_link { links: 3 } }'
has three_links "joint 3 (rad) = "
grep -q "joint 4 (rad)" "$OUT/three_links.svg" && fail "three links drawn with a fourth joint"

echo "scene_plot: passed (SVGs in $OUT)"
