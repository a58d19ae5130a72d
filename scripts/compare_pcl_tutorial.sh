#!/usr/bin/env bash
# PCL's correspondence-grouping tutorial, part-level: recognise the tutorial's milk carton in its scene with a
# one-part superquadric model and compare with the tutorial's own pipeline (SHOT + geometric consistency).
#   scripts/compare_pcl_tutorial.sh OUT [DATA_DIR]
# DATA_DIR (default: <checkout>/../shared/data/real/pcl) holds milk_model.pcd and milk_cartoon_all_small_clorox.pcd.
# Steps: 1. pcl_sq_fit the model cloud; 2. pcl_sq_make_model -> one-part model; 3. pcl_sq_recognize on the raw
# scene (segmented first; PCL_SQ_SEGMENT_THRESHOLD=D segments with pcl_sq_segment -threshold D instead);
# 4. pcl_sq_correspondence_grouping (the baseline); 5. OUT/report.md and OUT/summary.json; 6. OUT/snapshot.png
# (pcl_sq_render: the scene with both results as superquadrics).
# Exit status 77 (ctest's skip) when the data is absent. Tools from $PCL_SQ_BUILD_DIR/tools (default build/).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:?usage: compare_pcl_tutorial.sh OUT [DATA_DIR]}"
data="${2:-$root/../shared/data/real/pcl}"
bin="${PCL_SQ_BUILD_DIR:-$root/build}/tools"
model_cloud="$data/milk_model.pcd"
scene="$data/milk_cartoon_all_small_clorox.pcd"
if [ ! -f "$model_cloud" ] || [ ! -f "$scene" ]; then
  echo "skipped: $model_cloud or $scene is absent"
  exit 77
fi
command -v python3 > /dev/null || { echo "error: python3 is needed (scripts/debian-packages.txt)" >&2; exit 1; }
for t in pcl_sq_fit pcl_sq_make_model pcl_sq_recognize pcl_sq_correspondence_grouping; do
  [ -x "$bin/$t" ] || { echo "error: $bin/$t is not built" >&2; exit 1; }
done
mkdir -p "$out"
times="$out/times.txt"
: > "$times"
now () { date +%s.%N; }
elapsed () { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", b - a }'; }
# run NAME LOG command...: runs the command with its output in OUT/NAME.log, records its wall-clock seconds.
run () {
  local name="$1" start end
  shift
  start=$(now)
  if ! "$@" > "$out/$name.log" 2>&1; then
    echo "error: $name failed, see $out/$name.log" >&2
    tail -5 "$out/$name.log" >&2
    exit 1
  fi
  end=$(now)
  echo "$name $(elapsed "$start" "$end")" >> "$times"
}

echo "== 1. fitting the model cloud $model_cloud"
# Not -robust: the model cloud is one clean segmented view; the outlier model would treat its far side as open.
run fit "$bin/pcl_sq_fit" "$model_cloud" "$out/model_fit.pcd" -cost approx
grep -E "a=|rms" "$out/fit.log" | sed 's/^/   /' || true
echo "== 2. one-part model"
run make_model "$bin/pcl_sq_make_model" "$out/model_fit.pcd" "$out/milk_carton.json" -name milk_carton -units m
echo "== 3. pcl_sq_recognize on the scene"
if [ -n "${PCL_SQ_SEGMENT_THRESHOLD:-}" ]; then
  start=$(now)
  run segment "$bin/pcl_sq_segment" "$scene" "$out/scene_labels.pcd" "$out/scene_parts.pcd" \
    -threshold "$PCL_SQ_SEGMENT_THRESHOLD"
  echo "stage_Segmenting $(awk '$1 == "segment" { print $2 }' "$times")" >> "$times"
  run recognize_parts "$bin/pcl_sq_recognize" "$out/scene_parts.pcd" "$out/milk_carton.json" \
    -cloud "$out/scene_labels.pcd" -o "$out/detections.json" -trace
  echo "recognize $(elapsed "$start" "$(now)")" >> "$times"
else
  run recognize "$bin/pcl_sq_recognize" "$scene" "$out/milk_carton.json" -o "$out/detections.json" -trace
fi
# Stage times of our pipeline, from the tools' "> Stage ... [done, T ms" lines.
for stage in Segmenting Recognizing; do
  ms=$(cat "$out"/recognize*.log "$out"/segment.log 2>/dev/null | sed -n "s/^> $stage.*\[done, \([0-9.]*\) ms.*/\1/p" | head -1 || true)
  if [ -n "$ms" ]; then echo "stage_$stage $(awk -v m="$ms" 'BEGIN { printf "%.3f", m / 1000 }')" >> "$times"; fi
done
echo "== 4. the tutorial's pipeline (SHOT + geometric consistency)"
run baseline "$bin/pcl_sq_correspondence_grouping" "$model_cloud" "$scene" -o "$out/poses.json" \
  -model_sq "$out/model_fit.pcd"
echo "== 5. report"
python3 "$root/scripts/compare_pcl_tutorial.py" "$out/detections.json" "$out/poses.json" "$times" \
  "$out/report.md" "$out/summary.json" "$out/overlay_sq.pcd"
if [ -x "$bin/pcl_sq_render" ] && [ "$(grep -a '^POINTS' "$out/overlay_sq.pcd" | cut -d' ' -f2)" != 0 ]; then
  echo "== 6. snapshot (red: pcl_sq_recognize's part; blue: the fitted model at the baseline's pose)"
  # The tutorial's clouds have y and z flipped (the sensor looks along -z; ../shared/data/real/MANIFEST.md) and an
  # identity VIEWPOINT: render a copy whose VIEWPOINT turns the sensor 180 degrees about x (same header length).
  python3 - "$scene" "$out/scene_view.pcd" <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
header_end = data.index(b"\nDATA ")
header = data[:header_end].replace(b"\nVIEWPOINT 0 0 0 1 0 0 0", b"\nVIEWPOINT 0 0 0 0 1 0 0")
open(sys.argv[2], "wb").write(header + data[header_end:])
PY
  "$bin/pcl_sq_render" "$out/scene_view.pcd" "$out/overlay_sq.pcd" "$out/snapshot.png" -focus parts \
    -width 480 -height 360 -opacity 0.8 -point_size 1 > "$out/render.log" 2>&1 ||
    echo "warning: pcl_sq_render failed (see $out/render.log); no snapshot" >&2
  rm -f "$out/scene_view.pcd"
fi
