#!/usr/bin/env bash
# scripts/people_part_structure.py: limb pairs counted as separate, merged or fragmented and the torso's largest
# piece, on a labelled cloud built here (ASCII, and the same cloud binary_compressed); people not fully visible
# and parts under 30 points are left out; a set without X.people.json (people_learn) falls back to X.gt.json and
# counts every person; bad usage exits non-zero.
set -u
root="$1"
script="$root/scripts/people_part_structure.py"
command -v python3 > /dev/null || { echo "no python3: skipped"; exit 77; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/set" "$work/seg" "$work/segc" "$work/learnset"
python3 - "$work" <<'PY'
import json, struct, sys
w = sys.argv[1]
names = ["head", "torso", "upper_arm_1", "thigh_1", "upper_arm_2", "thigh_2", "forearm_1", "forearm_2", "shank_1", "shank_2"]
pts = []  # (segmentation label, true label)
def add(truth, seg, n): pts.extend([(seg, truth)] * n)
add(2, 1, 30); add(2, 2, 10)            # torso: largest piece 0.75
add(3, 3, 40); add(7, 3, 40)            # upper_arm_1 + forearm_1 in one part: merged
add(4, 4, 40); add(9, 5, 40)            # thigh_1, shank_1: separate
add(5, 6, 15); add(5, 7, 15); add(5, 12, 10); add(8, 8, 40)  # upper_arm_2 in three: fragmented
add(6, 9, 10); add(10, 10, 10)          # thigh_2 / shank_2 under 30 points: not counted
add(102, 11, 40); add(103, 11, 40)      # a second person, not fully visible: ignored
add(201, 13, 40)                        # another model's part (a figurine in the gt.json): never a person's
add(0, 0, 25)                           # background
people = {"format": "pcl_superquadric.people_ground_truth", "version": 1, "people": [
    {"object": 0, "fully_visible": True, "parts": [{"name": n, "label": i + 1} for i, n in enumerate(names)]},
    {"object": 1, "fully_visible": False, "parts": [{"name": n, "label": 101 + i} for i, n in enumerate(names)]}]}
json.dump(people, open(w + "/set/scene01.people.json", "w"))
# The same people as a scan's ground truth only (no visibility): objects with their parts' names and labels.
gt = {"format": "pcl_superquadric.scan_ground_truth", "version": 1, "objects": [
    {"model_name": "human", "parts": [{"name": n, "label": i + 1} for i, n in enumerate(names)]},
    {"model_name": "human", "parts": [{"name": n, "label": 101 + i} for i, n in enumerate(names)]},
    {"model_name": "figurine", "parts": [{"name": "torso", "label": 201}]}]}
json.dump(gt, open(w + "/learnset/scene01.gt.json", "w"))
head = "VERSION 0.7\nFIELDS label x y z input_label\nSIZE 4 4 4 4 4\nTYPE U F F F U\nCOUNT 1 1 1 1 1\nWIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\n" % (len(pts), len(pts))
with open(w + "/seg/scene01.labels.pcd", "w") as f:
    f.write(head + "DATA ascii\n" + "".join("%d 0 0 1 %d\n" % p for p in pts))
# binary_compressed: fields one after the other, LZF of literal runs only (at most 32 bytes each).
body = b"".join([struct.pack("<%dI" % len(pts), *[p[0] for p in pts]), struct.pack("<%df" % len(pts), *[0.0] * len(pts)) * 2,
                 struct.pack("<%df" % len(pts), *[1.0] * len(pts)), struct.pack("<%dI" % len(pts), *[p[1] for p in pts])])
lzf = b"".join(bytes([len(body[i:i + 32]) - 1]) + body[i:i + 32] for i in range(0, len(body), 32))
with open(w + "/segc/scene01.labels.pcd", "wb") as f:
    f.write((head + "DATA binary_compressed\n").encode() + struct.pack("<II", len(lzf), len(body)) + lzf)
PY
want="limb pairs: 1 separate, 1 merged, 1 fragmented (of 3); torso's largest piece: median 0.75 of its points (0.75-0.75, 1 torsos)"
failures=0
for seg in seg segc; do
  got=$(python3 "$script" "$work/set" "$work/$seg" 2>&1)
  [ "$got" = "$want" ] || { echo "FAIL ($seg): got '$got', want '$want'"; failures=$((failures + 1)); }
done
# Fallback to scene01.gt.json: the second person counts too (its torso, label 102, wholly in segment 11: share 1.00;
# its upper arm has no forearm points, so no pair), the figurine object does not.
want_all="limb pairs: 1 separate, 1 merged, 1 fragmented (of 3); torso's largest piece: median 0.88 of its points (0.75-1.00, 2 torsos)"
got=$(python3 "$script" "$work/learnset" "$work/seg" 2>&1)
[ "$got" = "$want_all" ] || { echo "FAIL (gt.json fallback): got '$got', want '$want_all'"; failures=$((failures + 1)); }
if python3 "$script" "$work/set" > /dev/null 2>&1; then echo "FAIL: one argument accepted"; failures=$((failures + 1)); fi
[ "$failures" -eq 0 ] && echo "people_part_structure: 4 passed" || exit 1
