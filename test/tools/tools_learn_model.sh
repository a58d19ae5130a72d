#!/usr/bin/env bash
# A reduced scripts/compare_learned_model.sh: 12 scans of the figurine made here with pcl_sq_synth (variants of the
# bundled isolated scan's scene: viewpoint turned by 30 degree steps, other joint angles and object heading, realistic
# parts), constraints learned from the ground-truth parts of 6 of them, recognition on the other 6 with Table 3
# (data/models/figurine.json) and with the learned model. Asserts what holds on this data (see README, "Learning a
# model's constraints"): the learned model detects at least as many held-out figurines, with at least as many good fits
# and no more false positives.
#   tools_learn_model.sh <tools dir> <source root>
set -euo pipefail
bin="$1"; root="$2"
command -v python3 > /dev/null || { echo "tools_learn_model: needs python3"; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
sets="$work/sets/isolated"
mkdir -p "$sets"
python3 - "$root/data/scans/isolated_walking_view1.scene.json" "$root/data/models/figurine.json" "$sets" <<'PY'
import json, math, sys
scene_path, model_path, out = sys.argv[1:4]
base = json.load(open(scene_path))
scans = []
for k in range(12):
    s = json.loads(json.dumps(base))
    s["seed"] = 4000 + k
    obj = s["objects"][0]
    obj["model"] = model_path
    obj["pose"]["euler_zyz_deg"][0] += 37.0 * k
    f = 0.4 + 0.07 * k
    obj["joint_angles_deg"] = {n: [a[0], a[1] * f * (1 if k % 3 else -1), a[2]] for n, a in obj["joint_angles_deg"].items()}
    x, y, z = s["sensor"]["position"]
    t = math.radians(30.0 * k)
    s["sensor"]["position"] = [x * math.cos(t) - y * math.sin(t), x * math.sin(t) + y * math.cos(t), z]
    name = "variant%02d" % k
    json.dump(s, open("%s/%s.scene.json" % (out, name), "w"), indent=1)
    scans.append({"name": name})
json.dump({"scans": scans}, open(out + "/index.json", "w"))
PY
for scene in "$sets"/*.scene.json; do
  stem="${scene%.scene.json}"
  "$bin/pcl_sq_synth" "$scene" "$stem.pcd" -gt "$stem.gt.pcd" -gt_json "$stem.gt.json" -threads 1 > /dev/null
done
SETS_DIR="$work/sets" MODES=gt_scan THREADS=1 PCL_SQ_BUILD_DIR="$bin/.." bash "$root/scripts/compare_learned_model.sh" "$work/out"
cat "$work/out/report.md" | sed -n '/^| model/,/^$/p'
# The same scans in the reverse order give the same bytes (the learning sorts its observations).
mapfile -t scans < "$work/out/learn_scans.txt"
reversed=(); for ((i = ${#scans[@]} - 1; i >= 0; i--)); do reversed+=("${scans[$i]}"); done
"$bin/pcl_sq_learn_model" "$root/data/models/figurine.json" "${reversed[@]}" -gt_parts -o "$work/reversed.json" > /dev/null
"$bin/pcl_sq_learn_model" "$root/data/models/figurine.json" "${scans[@]}" -gt_parts -o "$work/again.json" > /dev/null
cmp "$work/again.json" "$work/reversed.json" || { echo "tools_learn_model: the scans' order changed the output"; exit 1; }
cmp "$work/again.json" "$work/out/learned_gt.json" || { echo "tools_learn_model: two runs differ"; exit 1; }
python3 - "$work/out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
t, l = s["table3"]["gt_scan"], s["learned_gt"]["gt_scan"]
print("table3:", t)
print("learned_gt:", l)
ok = (l["detected"] >= t["detected"] and l["good"] >= t["good"] and
      l["false_positives"] <= t["false_positives"])
print("learned >= Table 3 (detected, good fits, false positives):", "yes" if ok else "NO")
sys.exit(0 if ok else 1)
PY
