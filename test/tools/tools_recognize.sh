#!/usr/bin/env bash
# pcl_sq_recognize: finds the figurine in ground-truth superquadric sets (with and without the labelled scan),
# writes the documented detections.json, is deterministic, and handles bad input with exit 1 (or an empty result
# with a warning), never a crash, never clobbering an existing output.
set -eu
bin="$1"; data="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
tool="$bin/pcl_sq_recognize"
models="$data/models"
scans="$data/scans"
"$tool" -h | grep -q "default"
# Two figurines among 31 other parts (ground-truth superquadrics).
"$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" "$models/h_object.json" -o "$work/det.json" > "$work/log.txt" 2>&1
# The JSON checks need python3 (not a build dependency): without it, grep for the essentials.
json_ok () { if command -v python3 > /dev/null; then python3 -c "$1" "$2"; else grep -q '"detections"' "$2"; fi; }
grep -c '"model": "figurine"' "$work/det.json" | grep -qx 2
if command -v python3 > /dev/null; then
python3 - "$work/det.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
dets = d["detections"]
assert len([x for x in dets if x["model"] == "figurine"]) == 2, dets
used = set()
for x in dets:
    assert set(x) >= {"model", "score", "matches", "pose", "parts"}, x.keys()
    assert len(x["pose"]) == 16 and x["pose"][12:] == [0, 0, 0, 1], x["pose"]
    for m in x["matches"]:
        assert set(m) == {"model_part", "scene_part"}
        if m["scene_part"] is not None:
            assert m["scene_part"] not in used, "scene part claimed twice"
            used.add(m["scene_part"])
    for p in x["parts"]:
        assert len(p["a"]) == 3 and len(p["e"]) == 2 and len(p["t"]) == 3 and len(p["euler_zyz"]) == 3
    if x["model"] == "figurine":
        objects = {m["scene_part"] // 100 for m in x["matches"] if m["scene_part"] is not None}
        assert len(objects) == 1, objects   # all parts from one simulated figurine
PY
fi
grep -q "Recognizing" "$work/log.txt"
# Deterministic.
"$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" "$models/h_object.json" -o "$work/det2.json" > /dev/null 2>&1
cmp "$work/det.json" "$work/det2.json"
# -trace: verified and rejected interpretations on stderr; -trace_all also the inconsistent matches, with the
# constraint each fails; neither changes the detections.
"$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" "$models/h_object.json" -o "$work/det_t.json" -trace \
  > /dev/null 2> "$work/trace.txt"
"$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" "$models/h_object.json" -o "$work/det_ta.json" -trace_all \
  > /dev/null 2> "$work/trace_all.txt"
cmp "$work/det.json" "$work/det_t.json"
cmp "$work/det.json" "$work/det_ta.json"
grep -q " verified \[accepted\]" "$work/trace.txt"
if grep -q " inconsistent " "$work/trace.txt"; then echo "-trace printed inconsistent matches" >&2; exit 1; fi
grep -Eq " inconsistent \[accepted\] (volume|extended volume|size|shape|distance)" "$work/trace_all.txt"
[ "$(wc -l < "$work/trace_all.txt")" -gt "$(wc -l < "$work/trace.txt")" ]
# With the labelled scan for verification, and the paper's search order.
"$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/det3.json" -cloud "$scans/complex_scene02.pcd" > /dev/null 2>&1
json_ok "import json,sys; d=json.load(open(sys.argv[1])); assert len(d['detections']) >= 1, d" "$work/det3.json"
grep -q '"model": "figurine"' "$work/det3.json"
# The labelled scan is organized and carries its VIEWPOINT: the matched parts are judged against free space
# (a fraction per part, small for the right figurine) and so is the whole object (its pooled fraction, a weighted
# mean of the parts', within -object_free_space 0.1); without the scan, or with -free_space 1 -object_free_space 1,
# they are not.
json_ok "import json,sys; d=json.load(open(sys.argv[1])); x=d['detections'][0]; f=[p['free_space'] for p in x['parts'] if p['error'] is not None and p['free_space'] is not None]; assert len(f) >= 5 and max(f) <= 0.3, f; assert min(f) - 1e-9 <= x['free_space'] <= min(0.1, max(f)) + 1e-9, (x['free_space'], f)" "$work/det3.json"
json_ok "import json,sys; d=json.load(open(sys.argv[1])); assert all(p['free_space'] is None for x in d['detections'] for p in x['parts']) and all(x['free_space'] is None for x in d['detections']), d" "$work/det.json"
"$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/det3off.json" -cloud "$scans/complex_scene02.pcd" -free_space 1 -object_free_space 1 > /dev/null 2>&1
json_ok "import json,sys; d=json.load(open(sys.argv[1])); assert all(p['free_space'] is None for x in d['detections'] for p in x['parts']) and all(x['free_space'] is None for x in d['detections']), d" "$work/det3off.json"
# -object_free_space 0 refuses every detection with any part in free space; with the part check off (-free_space 1)
# the fractions are still computed for the object check.
"$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/det3obj.json" -cloud "$scans/complex_scene02.pcd" -free_space 1 -object_free_space 0 > /dev/null 2>&1
json_ok "import json,sys; d=json.load(open(sys.argv[1])); assert all(x['free_space'] == 0 for x in d['detections']), d" "$work/det3obj.json"
# The score threshold P - M (-score_margin M, off by default): with P raised to 9, the 9-match detection (score
# under 9) is refused at M = 0 and kept at the off value 1 and at 0.5 as long as its score is at least 8.5.
sed 's/"min_real_matches": 5/"min_real_matches": 9/' "$models/figurine.json" > "$work/figurine_p9.json"
grep -q '"min_real_matches": 9' "$work/figurine_p9.json"
for m in 0 0.5 1; do
  "$tool" "$scans/complex_scene02.gt.pcd" "$work/figurine_p9.json" -o "$work/det3score$m.json" -cloud "$scans/complex_scene02.pcd" -score_margin $m > /dev/null 2>&1
done
json_ok "import json,sys; d=json.load(open(sys.argv[1]))['detections']; assert len(d) == 1 and d[0]['real_matches'] == 9 and 8 < d[0]['score'] < 9, d" "$work/det3score1.json"
json_ok "import json,sys; d=json.load(open(sys.argv[1]))['detections']; assert d == [], d" "$work/det3score0.json"
json_ok "import json,sys; d=json.load(open(sys.argv[1]))['detections']; s=json.load(open('$work/det3score1.json'))['detections'][0]['score']; assert len(d) == (1 if s >= 8.5 else 0), (d, s)" "$work/det3score0.5.json"
# The figurine model alone without the labelled scan: the reference of the part-grouping check below.
"$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/det_nocloud.json" > /dev/null 2>&1
grep -q '"model": "figurine"' "$work/det_nocloud.json"
# Part grouping (-group_parts R) needs the range image: without it the result is the default's byte for byte (with
# a warning); with it the figurines are still found, no scene part is claimed twice (a group's members included),
# and the result is the same for 1 and 2 threads.
"$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/det_group_nocloud.json" -group_parts 1.5 > "$work/group_warn.txt" 2>&1
cmp "$work/det_nocloud.json" "$work/det_group_nocloud.json"
grep -q "part grouping needs" "$work/group_warn.txt"
OMP_NUM_THREADS=1 "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/det_group1.json" -cloud "$scans/complex_scene02.pcd" -group_parts 1.5 > "$work/group_log.txt" 2>&1
OMP_NUM_THREADS=2 "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/det_group2.json" -cloud "$scans/complex_scene02.pcd" -group_parts 1.5 > /dev/null 2>&1
cmp "$work/det_group1.json" "$work/det_group2.json"
grep -q "part groups" "$work/group_log.txt"
# -group_fold: parts meeting in a concave fold are never grouped; 0 (any inward fold) finds at most the groups 180
# (no check) finds, and the default lies between.
groups_with () {
  "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/det_fold.json" -cloud "$scans/complex_scene02.pcd" \
    -group_parts 100 -group_fold "$1" 2>/dev/null | sed -n 's/.* \([0-9][0-9]*\) part groups.*/\1/p'
}
g0=$(groups_with 0); g10=$(groups_with 10); g180=$(groups_with 180)
echo "groups at R = 100: fold 0: $g0, 10: $g10, 180: $g180"
[ -n "$g0" ] && [ -n "$g180" ] && [ "$g0" -le "$g10" ] && [ "$g10" -le "$g180" ] && [ "$g0" -lt "$g180" ]
json_ok "import json,sys; d=json.load(open(sys.argv[1])); x=d['detections']; assert len([h for h in x if h['model'] == 'figurine']) >= 1, x; used=[l for h in x for m in h['matches'] for l in m.get('scene_parts', [m['scene_part']]) if l is not None]; assert len(used) == len(set(used)), used; assert all(m['scene_part'] == m['scene_parts'][0] for h in x for m in h['matches'] if 'scene_parts' in m)" "$work/det_group1.json"
# End to end with the committed model learned from the segmentation (figurine_segmented.json, the demo's): the
# bundled complex scan segmented by pcl_sq_segment's defaults, both figurines found (torso within 15 mm of the truth,
# scripts/recognition_report.py's rule) and no false positive.
# both_found DETECTIONS: both figurines of the bundled complex scan found, no false positive.
both_found () {
  if command -v python3 > /dev/null; then
    python3 - "$data/../scripts" "$scans/complex_scene02.gt.json" "$1" <<'PY'
import json, sys
sys.path.insert(0, sys.argv[1])
import recognition_report as rr
objects, results, claimed, false_positives = rr.evaluate_geometric(json.load(open(sys.argv[2])), json.load(open(sys.argv[3])), "figurine")
assert len(objects) == 2 and len(claimed) == 2 and false_positives == 0, (results, false_positives)
PY
  else grep -c '"model": "figurine"' "$1" | grep -qx 2; fi
}
"$bin/pcl_sq_segment" "$scans/complex_scene02.pcd" "$work/s02.labels.pcd" "$work/s02.parts.pcd" > /dev/null 2>&1
"$tool" "$work/s02.parts.pcd" "$models/figurine_segmented.json" -cloud "$work/s02.labels.pcd" -o "$work/det_s02.json" > "$work/log_s02.txt" 2>&1
both_found "$work/det_s02.json"
# Its learned up axis (README, "Support plane"): the table is the scan's support plane, both figurines stand within the
# model's limit of it; -up_angle 0 refuses every interpretation (none is exactly upright), -up_angle 180 checks none.
grep -q "support plane normal" "$work/log_s02.txt"
if command -v python3 > /dev/null; then
  python3 -c "import json,sys; m=json.load(open(sys.argv[2]))['verification']; d=json.load(open(sys.argv[1]))['detections']; assert len(d) >= 2 and all(0 <= x['up_angle_deg'] <= m['max_up_angle_deg'] for x in d), (d, m)" \
    "$work/det_s02.json" "$models/figurine_segmented.json"
fi
"$tool" "$work/s02.parts.pcd" "$models/figurine_segmented.json" -cloud "$work/s02.labels.pcd" -o "$work/det_s02up0.json" -up_angle 0 > /dev/null 2>&1
grep -q '"detections": \[\]' "$work/det_s02up0.json"
"$tool" "$work/s02.parts.pcd" "$models/figurine_segmented.json" -cloud "$work/s02.labels.pcd" -o "$work/det_s02up180.json" -up_angle 180 > /dev/null 2>&1
both_found "$work/det_s02up180.json"
# -group_convex likewise for ridges (outward folds; two faces of a box), on the segmented scan (the ground-truth parts
# have no piece of one part beside another), at R = 3 with the inward check off: 0 keeps fewer groups than 180, the
# default lies between (measured: 1, 7, 8; at R = 100 over 500 groups, a minute a run).
ridge_groups_with () {
  "$tool" "$work/s02.parts.pcd" "$models/figurine_segmented.json" -o "$work/det_fold.json" -cloud "$work/s02.labels.pcd" \
    -group_parts 3 -group_fold 180 -group_convex "$1" 2>/dev/null | sed -n 's/.* \([0-9][0-9]*\) part groups.*/\1/p'
}
c0=$(ridge_groups_with 0); c45=$(ridge_groups_with 45); c180=$(ridge_groups_with 180)
echo "groups of the segmented scan at R = 3 without the fold check: ridge 0: $c0, 45: $c45, 180: $c180"
[ -n "$c0" ] && [ -n "$c180" ] && [ "$c0" -le "$c45" ] && [ "$c45" -le "$c180" ] && [ "$c0" -lt "$c180" ]
# rejections_with NAME PHRASE OPTION VALUE: on the segmented scan, the trace's rejections saying PHRASE with OPTION
# VALUE (detections in $work/NAME.json).
rejections_with () {
  "$tool" "$work/s02.parts.pcd" "$models/figurine_segmented.json" -o "$work/$1.json" -cloud "$work/s02.labels.pcd" \
    -trace "$3" "$4" 2>&1 | grep -c "$2" || true
}
# -unseen_free_space F (default 0.3): an interpretation whose unmatched part hanging from a matched one would lie
# where the sensor saw through wherever it could hang is rejected, and said so in the trace (measured on this
# segmentation: none at 1 and at the default, 13 at 0, which allows no seen-through sample at all); the figurines
# found stay the same.
u1=$(rejections_with det_un1 "wherever it could hang" -unseen_free_space 1)
u0=$(rejections_with det_un0 "wherever it could hang" -unseen_free_space 0)
echo "unseen-wildcard rejections on the segmented scan: off $u1, at 0 $u0"
[ "$u1" -eq 0 ] && [ "$u0" -gt 0 ]
grep -c '"model": "figurine"' "$work/det_un0.json" | grep -qx 2
"$tool" "$scans/isolated_walking_view1.gt.pcd" "$models/figurine.json" -o "$work/det4.json" -paper_order 1 > /dev/null 2>&1
json_ok "import json,sys; d=json.load(open(sys.argv[1])); assert len(d['detections']) == 1, d" "$work/det4.json"
grep -c '"model": "figurine"' "$work/det4.json" | grep -qx 1
# A raw range image is segmented first (recover-and-select), then recognised; whatever it finds, the output is
# valid.
"$tool" "$scans/simple_h_object_view1.pcd" "$models/h_object.json" -o "$work/seg.json" > "$work/seg.txt" 2>&1
grep -q "Segmenting" "$work/seg.txt"
json_ok "import json,sys; d=json.load(open(sys.argv[1])); assert isinstance(d['detections'], list)" "$work/seg.json"
# Bad input: exit 1, no output, existing outputs untouched.
echo precious > "$work/keep.json"
expect_fail () {
  local rc=0
  timeout 120 "$@" > "$work/fail.txt" 2>&1 || rc=$?
  [ "$rc" -eq 1 ] || { echo "FAIL ($rc): $*"; cat "$work/fail.txt"; exit 1; }
  grep -qi "error" "$work/fail.txt" || { echo "no error message: $*"; exit 1; }
  [ "$(cat "$work/keep.json")" = precious ] || { echo "clobbered: $*"; exit 1; }
}
printf 'garbage\n' > "$work/garbage.pcd"
printf '{"format": "pcl_superquadric.object_model"}' > "$work/broken.json"
sed 's/"child": "head"/"child": "hand"/' "$models/figurine.json" > "$work/unknown_part.json"
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$work/unknown_part.json" -o "$work/keep.json"
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$work/broken.json" -o "$work/keep.json"
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$work/missing.json" -o "$work/keep.json"
expect_fail "$tool" "$work/garbage.pcd" "$models/figurine.json" -o "$work/keep.json"
expect_fail "$tool" "$work/missing.pcd" "$models/figurine.json" -o "$work/keep.json"
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json"                   # no -o
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" -o "$work/keep.json"                       # no model
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$models/figurine.json"
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -max_detections 0
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -tolerance nan
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -free_space -0.5
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -free_space nan
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -object_free_space -0.5
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -object_free_space nan
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -unseen_free_space -0.5
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -unseen_free_space nan
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -score_margin -0.1
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -score_margin 1.5
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -score_margin nan
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -open_joint -1
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -open_joint 2.5
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -open_joint 1001
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -open_joint nan
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -up_angle -1
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -up_angle 181
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -up_angle nan
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -group_parts -1
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -group_parts 101
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -group_parts nan
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -group_fold -1
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -group_fold 181
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -group_fold nan
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -group_convex -1
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -group_convex 181
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -group_convex nan
expect_fail "$tool" "$data/clouds/superellipsoid_one_sided.pcd" "$models/figurine.json" -o "$work/keep.json" # unorganized
printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n0 0 0\n1 1 1\n' > "$work/xyz.pcd"
expect_fail "$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/keep.json" -cloud "$work/xyz.pcd" # no label
# NaN parameters in a superquadric PCD: a clear error naming the part.
printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z a1 a2 a3 e1 e2 phi theta psi label support fit_error model_type\nSIZE 4 4 4 4 4 4 4 4 4 4 4 4 4 4 4\nTYPE F F F F F F F F F F F U U F U\nCOUNT 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n0 0 0 8 8 10 0.7 1 0 0 0 1 0 0 0\n0 0 25 nan 10 15 0.3 0.9 0 0 0 2 0 0 0\n' > "$work/nan.pcd"
expect_fail "$tool" "$work/nan.pcd" "$models/figurine.json" -o "$work/keep.json"
# An empty superquadric set: a warning, an empty result, exit 0.
printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z a1 a2 a3 e1 e2 phi theta psi label support fit_error model_type\nSIZE 4 4 4 4 4 4 4 4 4 4 4 4 4 4 4\nTYPE F F F F F F F F F F F U U F U\nCOUNT 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1\nWIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n' > "$work/empty.pcd"
"$tool" "$work/empty.pcd" "$models/figurine.json" -o "$work/empty.json" > "$work/warn.txt" 2>&1
grep -q "no parts" "$work/warn.txt"
json_ok "import json,sys; d=json.load(open(sys.argv[1])); assert d['detections'] == [], d" "$work/empty.json"
grep -q '"detections": \[\]' "$work/empty.json"
# Labels of the cloud matching no part: a warning, an empty result, exit 0.
printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n0 0 0 7777\n1 1 1 7777\n' > "$work/wrong_labels.pcd"
"$tool" "$scans/complex_scene02.gt.pcd" "$models/figurine.json" -o "$work/none.json" -cloud "$work/wrong_labels.pcd" > "$work/warn.txt" 2>&1
grep -q "labels of no scene part" "$work/warn.txt"
grep -q "cannot be verified" "$work/warn.txt"
json_ok "import json,sys; d=json.load(open(sys.argv[1])); assert d['detections'] == [], d" "$work/none.json"
grep -q '"detections": \[\]' "$work/none.json"
echo "tools_recognize: 1 passed, 0 failed"
