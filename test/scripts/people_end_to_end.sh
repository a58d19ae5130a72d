#!/usr/bin/env bash
# The human model's bar end to end (README, Human model): scripts/evaluate_people.sh regenerates the synthetic
# people sets (pcl_sq_make_sets -sensor kinect -sets people_learn,people), segments every scan with
# pcl_sq_segment -sensor kinect, learns the model from the segmentation of the 40 learning scans and recognises
# the 20 test scenes; at least 90% of the fully visible people must be found, with no false positive on the
# clutter, and the learned model must be the committed data/models/human_segmented.json. About 10 minutes on 2 cores. Usage: people_end_to_end.sh SOURCE_DIR BUILD_DIR
set -u
root="$1"
build="$2"
command -v python3 > /dev/null || { echo "no python3: skipped"; exit 77; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
if ! BUILD="$build" THREADS=2 bash "$root/scripts/evaluate_people.sh" "$work/out" > "$work/log" 2>&1; then
  tail -30 "$work/log"; echo "evaluate_people.sh failed"; exit 1
fi
grep "segmented\|reproduces" "$work/out/report.md" || true
grep -q "reproduces data/models/human_segmented.json: yes" "$work/out/report.md" ||
  { echo "learning from the segmentation no longer reproduces data/models/human_segmented.json"; exit 1; }
python3 - "$work/out/det_seg_learned_seg/score.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))["totals"]
found, visible, clutter = t["fully_visible_found"], t["fully_visible"], t["false_positives_on_clutter"]
print("learned from the segmentation, end to end: %d of %d fully visible people found, %d false positives "
      "(%d on clutter)" % (found, visible, t["false_positives"], clutter))
ok = visible > 0 and found >= 0.9 * visible and clutter == 0
print("people_end_to_end: %s" % ("1 passed, 0 failed" if ok else "0 passed, 1 failed"))
sys.exit(0 if ok else 1)
PY
