#!/usr/bin/env bash
# scripts/recognition_report.py's figures (the paper's Figs. 9-11 in the experiments' report): --pick-figures picks,
# in each set's index order, the first scan that shows each case (a simple scene and a single figurine recognised
# with a good fit, a complex scene with every figurine recognised, a miss, a false positive) and leaves out a case no
# scan shows; the report shows the rendered ones with their outcome, and says so when none was rendered. The report's
# Table 1 analogue counts each set's model parts, scene parts (from the tool's log), objects and objects found. The scenes
# are the bundled scans recognised on their ground-truth parts (gt_surface mode); the miss and the false positive are
# made by hand.
set -eu
bin="$1"; root="$2"
command -v python3 > /dev/null || { echo "no python3: skipped"; exit 77; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
scans="$root/data/scans"; models="$root/data/models"; report="$root/scripts/recognition_report.py"
sets="$work/sets"; out="$work/out"; mode=gt_surface
# add SET NAME SOURCE MODEL: a scan of SET named NAME, with SOURCE's ground truth, recognised with MODEL.
add() {
  mkdir -p "$sets/$1" "$out/$mode/$1"
  cp "$scans/$3.gt.json" "$sets/$1/$2.gt.json"
  "$bin/pcl_sq_recognize" "$scans/$3.gt.pcd" "$4" -o "$out/$mode/$1/$2.det.json" > "$out/$mode/$1/$2.log.txt" 2>&1
}
index() { # SET NAME...: the set's index.json, the scans in this order
  local set="$1"; shift
  python3 -c "import json,sys; print(json.dumps({'scans': [{'name': n} for n in sys.argv[1:]]}))" "$@" \
    > "$sets/$set/index.json"
}
add simple h "simple_h_object_view1" "$models/h_object.json"
add isolated walking isolated_walking_view1 "$models/figurine.json"
# A miss first in the index: the same figurine, nothing detected.
add isolated missed isolated_walking_view1 "$models/figurine.json"
echo '{"detections": []}' > "$out/$mode/isolated/missed.det.json"
add complex scene02 complex_scene02 "$models/figurine.json"
# A negative scene (no figurine) with a figurine detection: a false positive.
mkdir -p "$sets/negatives" "$out/$mode/negatives"
echo '{"objects": []}' > "$sets/negatives/empty.gt.json"
cp "$out/$mode/isolated/walking.det.json" "$out/$mode/negatives/empty.det.json"
index simple h; index isolated missed walking; index complex scene02; index negatives empty

python3 "$report" --pick-figures "$sets" "$out" "$mode" > "$work/picked.txt"
expected="simple $mode simple h
isolated $mode isolated walking
complex $mode complex scene02
miss $mode isolated missed
false_positive $mode negatives empty"
[ "$(cat "$work/picked.txt")" = "$expected" ] || { echo "picked:"; cat "$work/picked.txt"; echo "expected:"; echo "$expected"; exit 1; }

# Without the miss and the false positive (and with one complex figurine not found) those cases are left out and the
# complex figure falls back to the complex scene with the most figurines found.
index isolated walking; index negatives
python3 - "$out/$mode/complex/scene02.det.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["detections"] = d["detections"][:1]; json.dump(d, open(sys.argv[1], "w"))
PY
python3 "$report" --pick-figures "$sets" "$out" "$mode" > "$work/picked2.txt"
expected="simple $mode simple h
isolated $mode isolated walking
complex $mode complex scene02
miss $mode complex scene02"
[ "$(cat "$work/picked2.txt")" = "$expected" ] || { echo "picked:"; cat "$work/picked2.txt"; exit 1; }

# The report: no figure section without figures.txt; a note when nothing was rendered; the rendered ones with their
# three panels and outcome.
python3 "$report" "$sets" "$out" "$mode" > "$work/report0.md"
if grep -q "^## Figures" "$work/report0.md"; then echo "a figure section without figures"; exit 1; fi
mkdir -p "$out/figures"
cp "$work/picked2.txt" "$out/figures/figures.txt"
python3 "$report" "$sets" "$out" "$mode" > "$work/report1.md"
grep -q "No figure was rendered" "$work/report1.md"
for suffix in .png .parts.png .selected.png; do touch "$out/figures/isolated$suffix" "$out/figures/miss$suffix"; done
python3 "$report" "$sets" "$out" "$mode" > "$work/report2.md"
grep -q "^\*\*A single figurine, recognised with a good fit (the paper's Fig. 10)\*\* — mode \`$mode\`, isolated/walking: 1 of 1 figurine objects found (.* good fit); 0 false positives" "$work/report2.md"
grep -q "^\*\*A figurine missed\*\* — mode \`$mode\`, complex/scene02: 1 of 2 figurine objects found .*; missed: " "$work/report2.md"
grep -q "^| !\[scene parts\](figures/isolated.parts.png) | !\[selected\](figures/isolated.selected.png) | !\[verification\](figures/isolated.png) |" "$work/report2.md"
grep -q "^| $mode | simple | 1 | 3 | 7 / 7 | 1 | 1 | [0-9]* / [0-9]* |$" "$work/report2.md"
grep -q "^| $mode | complex | 1 | 10 | 51 / 51 | 2 | 1 | [0-9]* / [0-9]* |$" "$work/report2.md"
grep -q "^| $mode | isolated | 1 | 10 | 10 / 10 | 1 | 1 | [0-9]* / [0-9]* |$" "$work/report2.md"
if grep -q "figures/simple\|figures/complex" "$work/report2.md"; then echo "a figure that was not rendered is shown"; exit 1; fi
echo "recognition_report_figures: 1 passed, 0 failed"
