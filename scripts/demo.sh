#!/usr/bin/env bash
# The whole system on bundled data, outputs in out/demo/ (or $1):
#  1. fit a superquadric to a bundled one-sided cloud (fitted_sq.pcd, demo.png);
#  2. segment the bundled complex scan data/scans/complex_scene02.pcd (two figurines among clutter) into
#     superquadrics and planes (scene_labels.pcd, scene_parts.pcd, scene_labels.png, scene_segmentation.png);
#  3. recognise the figurine among the segmented parts with the model learned from the segmentation of a separate
#     simulated learning set, data/models/figurine_segmented.json (detections_segmented.json,
#     detections_segmented.png), and, to show the recognition stage on its own, the paper's model (Table 3,
#     data/models/figurine.json) among the scan's ground-truth parts (detections_gt.json, detections.png);
#  4. print a short summary.
# Step 0 installs the missing Debian packages and builds, printing its progress.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
echo "== 0. setup and build: missing Debian packages (scripts/setup.sh), then a Release build in build/"
echo "   (the first time: a few minutes of packages and about 10 minutes of compiling on 2 cores)"
bash "$root/scripts/setup.sh"
# One line per target instead of every compiler call (compiler messages still go to stderr).
bash "$root/scripts/build.sh" | { grep --line-buffered -E '^\[ *[0-9]+%\] (Built target|Linking)' || true; }
bin="${PCL_SQ_BUILD_DIR:-$root/build}/tools"
out="${1:-$root/out/demo}"
mkdir -p "$out"
cloud="$root/data/clouds/superellipsoid_one_sided.pcd"
scan="$root/data/scans/complex_scene02"
model="$root/data/models/figurine.json"
learned="$root/data/models/figurine_segmented.json"
echo "== 1. fitting a superquadric to $cloud"
"$bin/pcl_sq_fit" "$cloud" "$out/fitted_sq.pcd" -robust -surface "$out/fitted_surface.pcd"
"$bin/pcl_sq_render" "$cloud" "$out/fitted_sq.pcd" "$out/demo.png"
echo "== 2. segmenting $scan.pcd"
"$bin/pcl_sq_segment" "$scan.pcd" "$out/scene_labels.pcd" "$out/scene_parts.pcd" \
  -label_image "$out/scene_labels.png" -render "$out/scene_segmentation.png" 2> "$out/segment.log"
grep -E "^\[done|Segmenting" "$out/segment.log" | tail -1 || true
"$bin/pcl_sq_evaluate_segmentation" "$scan.pcd" "$out/scene_labels.pcd" -min_size 200 2>/dev/null | tail -1 \
  > "$out/segmentation_score.txt"
echo "== 3. recognising the figurine"
"$bin/pcl_sq_recognize" "$out/scene_parts.pcd" "$learned" -cloud "$out/scene_labels.pcd" \
  -o "$out/detections_segmented.json" -render "$out/detections_segmented.png" 2> "$out/recognize_segmented.log"
"$bin/pcl_sq_recognize" "$scan.gt.pcd" "$model" -cloud "$scan.pcd" -o "$out/detections_gt.json" \
  -render "$out/detections.png" 2> "$out/recognize_gt.log"
count () { grep -o '"model"' "$1" | wc -l | tr -d ' '; }
echo "== summary"
echo "segmentation of complex_scene02 (ground truth: 2 figurines + clutter): $(cat "$out/segmentation_score.txt")"
echo "  parts found: $(grep -a '^POINTS' "$out/scene_parts.pcd" | cut -d' ' -f2)"
echo "figurines recognised among the segmented parts (figurine_segmented.json): $(count "$out/detections_segmented.json") (of 2)"
echo "figurines recognised among the ground-truth parts (figurine.json, Table 3): $(count "$out/detections_gt.json") (of 2)"
echo "demo outputs in $out: fitted_sq.pcd demo.png scene_labels.pcd scene_parts.pcd scene_labels.png"
echo "  scene_segmentation.png detections_segmented.json detections_segmented.png detections_gt.json detections.png"
