#!/usr/bin/env bash
# pcl_sq_learn_model's own segmentation (the default) gives the same learned model as learning from pcl_sq_segment's
# outputs (-segmented DIR), and with another thread count: on the bundled isolated scan.
#   tools_learn_model_segmenting.sh <tools dir> <source root>
set -euo pipefail
bin="$1"; root="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
scan="$root/data/scans/isolated_walking_view1.pcd"; model="$root/data/models/figurine.json"
"$bin/pcl_sq_segment" "$scan" "$work/isolated_walking_view1.labels.pcd" "$work/isolated_walking_view1.parts.pcd" \
  -threads 1 > /dev/null 2>&1
"$bin/pcl_sq_learn_model" "$model" "$scan" -segmented "$work" -min_observations 1 -o "$work/from_files.json" > /dev/null
"$bin/pcl_sq_learn_model" "$model" "$scan" -min_observations 1 -threads 2 -o "$work/segmented_here.json" \
  > "$work/log.txt"
grep -q "Segmenting $scan" "$work/log.txt" || { echo "no segmentation stage in the log"; cat "$work/log.txt"; exit 1; }
grep -q "head volume: 1 observations, observed" "$work/log.txt" || { echo "the head was not observed"; cat "$work/log.txt"; exit 1; }
cmp "$work/from_files.json" "$work/segmented_here.json"
echo "tools_learn_model_segmenting: same model from pcl_sq_segment's files and from the tool's own segmentation"
