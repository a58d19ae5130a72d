#!/usr/bin/env bash
# Every tool on a small Kinect-mode scan (metres, 320 x 240, depth noise growing with z^2, disparity steps,
# missing depth at edges) with default options: pcl_sq_synth, pcl_sq_segment (thresholds from the estimated
# noise), pcl_sq_evaluate_segmentation (the box and the cylinder are correct detections at T = 0.8),
# pcl_sq_fit (the box's size within 10%), pcl_sq_recognize (a metre-scale H-object found among the
# ground-truth parts, verified against the Kinect points) and pcl_sq_render (when Xvfb is there).
set -eu
bin="$1"; models="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
# The H-object model at three times its size, in metres.
python3 - "$models/h_object.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
s = 0.003
m["units"] = "m"; m["name"] = "h_object_m"
for p in m["parts"]:
    p["a"] = [x * s for x in p["a"]]
for j in m["joints"]:
    j["r_parent"] = [x * s for x in j["r_parent"]]; j["r_child"] = [x * s for x in j["r_child"]]
for c in m["constraints"].values():
    if "volume" in c: c["volume"] = [x * s ** 3 for x in c["volume"]]
    if "size" in c: c["size"] = [[x * s for x in r] for r in c["size"]]
    for d in c.get("distance", []): d["range"] = [x * s for x in d["range"]]
json.dump(m, open("h_m.json", "w"), indent=1)
PY
cat > scene.json <<'JSON'
{"format": "pcl_superquadric.scene", "version": 1, "units": "m",
 "objects": [{"model": "h_m.json", "pose": {"t": [0.0, 0.05, 0.09], "euler_zyz_deg": [10, 0, 0]}}],
 "boxes": [{"size": [0.08, 0.06, 0.05], "t": [-0.22, 0.0, 0.05], "euler_zyz_deg": [20, 0, 0]}],
 "superquadrics": [{"a": [0.04, 0.04, 0.09], "e": [0.1, 1.0], "t": [0.22, -0.05, 0.09]}],
 "planes": [{"point": [0, 0, 0], "normal": [0, 0, 1]}],
 "sensor": {"model": "kinect", "width": 320, "height": 240, "position": [0, -0.8, 0.7], "look_at": [0, 0, 0.05]},
 "seed": 7}
JSON
"$bin/pcl_sq_synth" scene.json scan.pcd -gt gt.pcd -gt_json gt.json > synth.log
grep -q "edge pixels" synth.log
head -c 400 scan.pcd | grep -a -q "^WIDTH 320"
grep -q '"model": "kinect"' gt.json

"$bin/pcl_sq_segment" scan.pcd labels.pcd parts.pcd > segment.log 2>&1 || { cat segment.log; exit 1; }
"$bin/pcl_sq_evaluate_segmentation" scan.pcd labels.pcd > eval.txt
cat eval.txt
for label in 100001 200001; do
  grep -E "^ +$label +[0-9]+ +correct" eval.txt > /dev/null || { echo "ground-truth part $label not a correct detection"; exit 1; }
done

# Smoothed first (-smooth 3): the depth is quantised, so points move, and the objects stay correct detections.
"$bin/pcl_sq_segment" scan.pcd labels_s.pcd parts_s.pcd -smooth 3 > segment_s.log 2>&1 || { cat segment_s.log; exit 1; }
grep -q "smoothed [1-9][0-9]* points" segment_s.log || { cat segment_s.log; echo "no point smoothed"; exit 1; }
"$bin/pcl_sq_evaluate_segmentation" scan.pcd labels_s.pcd > eval_s.txt
for label in 100001 200001; do
  grep -E "^ +$label +[0-9]+ +correct" eval_s.txt > /dev/null || { cat eval_s.txt; echo "smoothed: $label not correct"; exit 1; }
done

# -sensor kinect is -threshold 0.01 -smooth 3; explicit options override it.
"$bin/pcl_sq_segment" scan.pcd labels_k.pcd parts_k.pcd -sensor kinect > segment_k.log 2>&1 || { cat segment_k.log; exit 1; }
"$bin/pcl_sq_segment" scan.pcd labels_k2.pcd parts_k2.pcd -threshold 0.01 -smooth 3 > /dev/null 2>&1
cmp labels_k.pcd labels_k2.pcd
cmp parts_k.pcd parts_k2.pcd
"$bin/pcl_sq_segment" scan.pcd labels_k3.pcd parts_k3.pcd -sensor kinect -smooth 0 > /dev/null 2>&1
"$bin/pcl_sq_segment" scan.pcd labels_k4.pcd parts_k4.pcd -threshold 0.01 > /dev/null 2>&1
cmp labels_k3.pcd labels_k4.pcd
cmp parts_k3.pcd parts_k4.pcd
"$bin/pcl_sq_segment" scan.pcd labels_k6.pcd parts_k6.pcd -sensor kinect -threshold 0.02 > /dev/null 2>&1
"$bin/pcl_sq_segment" scan.pcd labels_k7.pcd parts_k7.pcd -threshold 0.02 -smooth 3 > /dev/null 2>&1
cmp labels_k6.pcd labels_k7.pcd
cmp parts_k6.pcd parts_k7.pcd
if "$bin/pcl_sq_segment" scan.pcd labels_k5.pcd parts_k5.pcd -sensor lidar > /dev/null 2>&1; then echo "-sensor lidar accepted"; exit 1; fi

"$bin/pcl_sq_fit" scan.pcd fit.pcd -label 200001 > fit.log 2>&1 || { cat fit.log; exit 1; }
# a = (.., .., ..) in any order: the box's half extents 0.08, 0.06, 0.05.
sizes=$(sed -n 's/.*a=(\([^)]*\)).*/\1/p' fit.log | tr -d ' ' | tr ',' '\n' | sort -g | tr '\n' ' ')
echo "fitted box half extents: $sizes"
python3 -c "
import sys
got = sorted(float(x) for x in '$sizes'.split())
want = [0.05, 0.06, 0.08]
sys.exit(0 if all(abs(g - w) <= 0.1 * w for g, w in zip(got, want)) else 1)" || { echo "box size off"; exit 1; }

"$bin/pcl_sq_recognize" gt.pcd h_m.json -o det.json -cloud scan.pcd > recognize.log 2>&1 || { cat recognize.log; exit 1; }
python3 -c "
import json, sys
d = json.load(open('det.json'))['detections']
ok = any(x['model'] == 'h_object_m' and x['real_matches'] == 3 for x in d)
sys.exit(0 if ok else 1)" || { cat recognize.log; echo "H-object not recognised"; exit 1; }

# The whole pipeline from the raw scan, smoothed first: the option reaches the segmentation.
"$bin/pcl_sq_recognize" scan.pcd h_m.json -o det_raw.json -threshold 0.01 -smooth 3 > recognize_raw.log 2>&1 ||
  { cat recognize_raw.log; exit 1; }
grep -q "smoothed [1-9][0-9]* points" recognize_raw.log || { cat recognize_raw.log; echo "raw scan not smoothed"; exit 1; }
grep -q "threshold 0.010000" recognize_raw.log || { cat recognize_raw.log; echo "-threshold did not reach the segmentation"; exit 1; }
python3 -c "import json; json.load(open('det_raw.json'))['detections']"
# -sensor kinect reaches pcl_sq_recognize's segmentation too (the same detections as the explicit options).
"$bin/pcl_sq_recognize" scan.pcd h_m.json -o det_raw_k.json -sensor kinect > recognize_raw_k.log 2>&1 ||
  { cat recognize_raw_k.log; exit 1; }
grep -q "threshold 0.010000" recognize_raw_k.log || { cat recognize_raw_k.log; echo "-sensor kinect: no 1 cm threshold"; exit 1; }
cmp det_raw.json det_raw_k.json

if command -v xvfb-run > /dev/null 2>&1 && [ -x "$bin/pcl_sq_render" ]; then
  "$bin/pcl_sq_render" labels.pcd parts.pcd out.png > render.log 2>&1 || { cat render.log; exit 1; }
  test -s out.png
fi
echo "tools_kinect: 1 passed, 0 failed"
