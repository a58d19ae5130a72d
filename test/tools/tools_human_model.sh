#!/usr/bin/env bash
# The human model (data/models/human.json) at Kinect scale, on ground-truth parts:
#  1. three people (standing facing the sensor, walking, gesturing; realistic parts) 2.6-3.4 m from a Kinect-mode
#     sensor, none hidden, beside a table-sized box and a pole: each found (torso within 0.25 m), nothing else;
#  2. clutter alone (furniture-like boxes, poles): no detection;
#  3. pcl_sq_make_sets -sets people -scenes 3: the people ground truth (X.people.json) and no false positive
#     (scored by scripts/evaluate_people.py).
# The bar on the whole 20-scene set (>= 90% of the fully visible people) is measured by scripts/evaluate_people.sh.
set -eu
bin="$1"; src="$(cd "$2" && pwd)"
work="$(mktemp -d)"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
model="$src/data/models/human.json"
sensor='"sensor": {"model": "kinect", "position": [0, 0, 1.3], "look_at": [0, 3, 0.9], "up": [0, 0, 1]}'
floor='"planes": [{"point": [0, 0, 0], "normal": [0, 0, 1]}]'
cat > "$work/people.json" <<JSON
{"format": "pcl_superquadric.scene", "version": 1, "units": "m", $sensor, $floor,
 "objects": [
  {"model": "$model", "pose": {"t": [-0.9, 3.2, 1.18], "euler_zyz_deg": [0, 0, 0]},
   "joint_angles_deg": {"upper_arm_1": [180, 8, -180], "upper_arm_2": [0, 8, 0], "forearm_1": [90, 10, -90]}},
  {"model": "$model", "pose": {"t": [0.1, 2.7, 1.16], "euler_zyz_deg": [35, 0, 0]},
   "joint_angles_deg": {"thigh_1": [90, 25, -90], "thigh_2": [-90, 12, 90], "shank_2": [-90, 40, 90],
                        "upper_arm_1": [-90, 20, 90], "upper_arm_2": [90, 20, -90], "forearm_2": [90, 30, -90]}},
  {"model": "$model", "pose": {"t": [1.1, 3.4, 1.18], "euler_zyz_deg": [18, 0, 0]},
   "joint_angles_deg": {"upper_arm_1": [135, 120, -135], "forearm_1": [90, 60, -90], "head": [30, 10, -30]}}],
 "boxes": [{"size": [0.5, 0.35, 0.38], "t": [-1.6, 2.3, 0.38], "euler_zyz_deg": [20, 0, 0]}],
 "superquadrics": [{"a": [0.03, 0.03, 0.8], "e": [0.1, 1.0], "t": [0.65, 2.2, 0.8], "euler_zyz_deg": [0, 0, 0]}],
 "realism": {"level": "realistic"}, "seed": 11}
JSON
cat > "$work/clutter.json" <<JSON
{"format": "pcl_superquadric.scene", "version": 1, "units": "m", $sensor, $floor,
 "boxes": [{"size": [0.5, 0.35, 0.38], "t": [-1.0, 2.6, 0.38], "euler_zyz_deg": [20, 0, 0]},
           {"size": [0.25, 0.25, 0.45], "t": [0.2, 3.2, 0.45], "euler_zyz_deg": [-10, 0, 0]},
           {"size": [0.6, 0.3, 0.22], "t": [1.2, 2.4, 0.22], "euler_zyz_deg": [40, 0, 0]}],
 "superquadrics": [{"a": [0.03, 0.03, 0.8], "e": [0.1, 1.0], "t": [-0.3, 2.0, 0.8], "euler_zyz_deg": [0, 0, 0]},
                   {"a": [0.045, 0.045, 0.9], "e": [0.1, 1.0], "t": [0.8, 3.5, 0.9], "euler_zyz_deg": [0, 0, 0]}],
 "realism": {"level": "realistic"}, "seed": 12}
JSON
for s in people clutter; do
  "$bin/pcl_sq_synth" "$work/$s.json" "$work/$s.pcd" -gt "$work/$s.gt.pcd" -gt_json "$work/$s.gt.json" > /dev/null
  "$bin/pcl_sq_recognize" "$work/$s.gt.pcd" "$model" -cloud "$work/$s.pcd" -o "$work/$s.det.json" > "$work/$s.log" 2>&1
done
python3 - "$work" <<'PY'
import json, math, sys
w = sys.argv[1]
gt = json.load(open(w + "/people.gt.json"))
torsos = [[p["t"] for p in o["parts"] if p["name"] == "torso"][0] for o in gt["objects"]]
for o in gt["objects"]:
    hidden = [p["name"] for p in o["parts"] if p["support"] < 30]
    assert not hidden or o is gt["objects"][1], "unexpectedly hidden parts: %s" % hidden
dets = json.load(open(w + "/people.det.json"))["detections"]
found = set()
for d in dets:
    t = [p["t"] for p in d["parts"] if p["model_part"] == "torso"][0]
    k = min(range(len(torsos)), key=lambda i: math.dist(t, torsos[i]))
    assert math.dist(t, torsos[k]) < 0.25 and k not in found, "false positive at %s" % t
    found.add(k)
assert found == {0, 1, 2}, "people found: %s of 0, 1, 2" % sorted(found)
clutter = json.load(open(w + "/clutter.det.json"))["detections"]
assert not clutter, "%d detection(s) on clutter alone" % len(clutter)
PY
# The people set's first scenes: ground truth of visibility, and no false positive.
"$bin/pcl_sq_make_sets" "$work/sets" -sensor kinect -sets people -scenes 3 -models "$src/data/models" > /dev/null
n=$(ls "$work"/sets/people/*.people.json | wc -l)
[ "$n" -eq 3 ] || { echo "expected 3 people files, got $n"; exit 1; }
grep -q '"fully_visible_people"' "$work/sets/people/index.json"
mkdir -p "$work/det"
for g in "$work"/sets/people/scene0?.gt.pcd; do
  b="$(basename "$g" .gt.pcd)"
  "$bin/pcl_sq_recognize" "$g" "$model" -cloud "$work/sets/people/$b.pcd" -o "$work/det/$b.det.json" > /dev/null 2>&1
done
line=$(python3 "$src/scripts/evaluate_people.py" "$work/sets/people" "$work/det" gt)
echo "$line"
echo "$line" | grep -q "false positives 0, on clutter 0" || { echo "false positives in the people set"; exit 1; }
rc=0; "$bin/pcl_sq_make_sets" "$work/x" -sensor kinect -sets people -scenes 0 > /dev/null 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { echo "-scenes 0: exit $rc"; exit 1; }
rc=0; "$bin/pcl_sq_make_sets" "$work/x" -sets people > /dev/null 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { echo "people without -sensor kinect: exit $rc"; exit 1; }
echo "tools_human_model: 1 passed, 0 failed"
