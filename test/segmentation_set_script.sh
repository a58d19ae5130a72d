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
echo "segmentation_set_script: 1 passed, 0 failed"
