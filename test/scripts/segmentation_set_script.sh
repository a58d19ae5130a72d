#!/usr/bin/env bash
# scripts/evaluate_segmentation_set.sh segments each scan of a folder, scores it against the scan's own labels and
# prints a per-scan table and a total line whose counts add up.
set -eu
root="$1"; build="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir "$work/set"
cp "$root/data/scans/simple_h_object_view1.pcd" "$root/data/scans/simple_h_object_view1.gt.pcd" "$work/set/"
PCL_SQ_BUILD_DIR="$build" bash "$root/scripts/evaluate_segmentation_set.sh" "$work/set" "$work/out" -threads 2 \
  > "$work/table.txt"
cat "$work/table.txt"
row=$(grep '^simple_h_object_view1 ' "$work/table.txt")
total=$(tail -1 "$work/table.txt")
echo "$total" | grep -q '^total 1 scans: gt [1-9]'
# The total repeats the only row's counts.
read -r _ g c o u m n _ <<< "$row"
echo "$total" | grep -q "gt $g, correct $c (.*), over $o, under $u, missed $m, noise $n," || { echo "total != row"; exit 1; }
test -s "$work/out/simple_h_object_view1.labels.pcd"
# MERGE_COAXIAL=1 on an ideal figurine with straight elbows (its neutral pose): each visible straight arm is one
# region, and the bound line counts those arms' parts (2 per visible arm) out of the regions scored part by part.
if command -v python3 > /dev/null; then
  mkdir "$work/tubes"
  cat > "$work/fig.json" <<JSON
{"format": "pcl_superquadric.scene", "version": 1, "units": "mm", "seed": 2007, "noise": {"range_sigma": 0.2},
 "objects": [{"model": "$root/data/models/figurine.json", "pose": {"euler_zyz_deg": [86.421, 0, 0], "t": [0, 0, 77]}}],
 "planes": [{"normal": [0, 0, 1], "point": [0, 0, 0]}],
 "sensor": {"width": 450, "height": 450, "fov_deg": 30, "look_at": [0, 0, 40],
            "position": [325.005, 325.005, 425.673], "up": [0, 0, 1]}}
JSON
  "$build/tools/pcl_sq_synth" "$work/fig.json" "$work/tubes/fig.pcd" -gt_json "$work/tubes/fig.gt.json" > /dev/null
  MERGE_COAXIAL=1 PCL_SQ_BUILD_DIR="$build" bash "$root/scripts/evaluate_segmentation_set.sh" "$work/tubes" \
    "$work/out_tubes" -threads 2 > "$work/tubes.txt"
  cat "$work/tubes.txt"
  bound=$(grep '^part by part: ' "$work/tubes.txt")
  read -r members regions most <<< "$(echo "$bound" | sed -E 's/part by part: ([0-9]+) of ([0-9]+) regions .* at most ([0-9]+) .*/\1 \2 \3/')"
  [ "$members" -ge 2 ] && [ $((members % 2)) -eq 0 ] && [ "$most" -eq $((regions - members)) ] || { echo "bad bound: $bound"; exit 1; }
fi
echo "segmentation_set_script: 1 passed, 0 failed"
