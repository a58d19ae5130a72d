#!/usr/bin/env bash
# pcl_sq_segment: labels.pcd keeps every input field and the sensor pose and adds 'label' (the input's own label
# renamed 'input_label'); parts.pcd is a superquadric PCD whose labels match; bad input exits 1 and leaves
# existing outputs alone.
set -eu
bin="$1"; data="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
scan="$data/scans/simple_h_object_view1.pcd"
"$bin/pcl_sq_segment" -h | grep -q "default"
"$bin/pcl_sq_segment" "$scan" "$work/labels.pcd" "$work/parts.pcd" -threads 2 > "$work/log.txt" 2>&1
grep -q "descriptions" "$work/log.txt"          # progress on stderr
fields=$(head -c 600 "$work/labels.pcd" | grep -a "^FIELDS")
for f in x y z input_label label; do echo " $fields " | grep -q " $f " || { echo "missing field $f: $fields"; exit 1; }; done
head -c 600 "$work/labels.pcd" | grep -a -q "^WIDTH 450"
[ "$(head -c 600 "$work/labels.pcd" | grep -a '^VIEWPOINT')" = "$(head -c 600 "$scan" | grep -a '^VIEWPOINT')" ]
head -c 600 "$work/parts.pcd" | grep -a -q "model_type"
# The label image: a PNG of the scan's size, written without a display.
"$bin/pcl_sq_segment" "$scan" "$work/labels_i.pcd" "$work/parts_i.pcd" -label_image "$work/labels.png" > /dev/null 2>&1
[ "$(head -c 8 "$work/labels.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "not a PNG"; exit 1; }
[ "$(od -An -j16 -N8 -tx1 "$work/labels.png" | tr -d ' \n')" = "000001c2000001c2" ] || { echo "PNG not 450x450"; exit 1; }
cmp "$work/labels.pcd" "$work/labels_i.pcd"
# Same result with one thread.
"$bin/pcl_sq_segment" "$scan" "$work/labels1.pcd" "$work/parts1.pcd" -threads 1 > /dev/null 2>&1
cmp "$work/labels.pcd" "$work/labels1.pcd"
cmp "$work/parts.pcd" "$work/parts1.pcd"
# The depth prior of the final fits (-depth_prior, on by default) changes the parts' superquadrics, not the labels.
"$bin/pcl_sq_segment" "$scan" "$work/labels_p0.pcd" "$work/parts_p0.pcd" -depth_prior 0 > /dev/null 2>&1
cmp "$work/labels.pcd" "$work/labels_p0.pcd"
if cmp -s "$work/parts.pcd" "$work/parts_p0.pcd"; then echo "-depth_prior 0 changed no part"; exit 1; fi
# The evaluation tool reads the result.
"$bin/pcl_sq_evaluate_segmentation" "$scan" "$work/labels.pcd" | tail -1 | grep -q "^hoover T=0.80"
echo precious > "$work/keep.pcd"
expect_fail () {
  local rc=0
  timeout 120 "$@" > /dev/null 2>&1 || rc=$?
  [ "$rc" -eq 1 ] || { echo "FAIL ($rc): $*"; exit 1; }
  [ "$(cat "$work/keep.pcd")" = precious ] || { echo "clobbered: $*"; exit 1; }
}
printf 'garbage\n' > "$work/garbage.pcd"
expect_fail "$bin/pcl_sq_segment" "$data/clouds/superellipsoid_one_sided.pcd" "$work/keep.pcd" "$work/p.pcd" # unorganized
expect_fail "$bin/pcl_sq_segment" "$work/garbage.pcd" "$work/keep.pcd" "$work/p.pcd"
expect_fail "$bin/pcl_sq_segment" "$work/missing.pcd" "$work/keep.pcd" "$work/p.pcd"
expect_fail "$bin/pcl_sq_segment" "$scan" "$scan" "$work/p.pcd"
expect_fail "$bin/pcl_sq_segment" "$scan" "$work/keep.pcd" "$work/keep.pcd"
expect_fail "$bin/pcl_sq_segment" "$scan" "$work/keep.pcd" "$work/p.pcd" -threshold -1
expect_fail "$bin/pcl_sq_segment" "$scan" "$work/keep.pcd" "$work/p.pcd" -seed_window 0
expect_fail "$bin/pcl_sq_segment" "$scan" "$work/keep.pcd" "$work/p.pcd" -families boxes
expect_fail "$bin/pcl_sq_segment" "$scan" "$work/keep.pcd" "$work/p.pcd" -depth_prior -1
expect_fail "$bin/pcl_sq_segment" "$scan" "$work/keep.pcd" "$work/p.pcd" -depth_prior abc
expect_fail "$bin/pcl_sq_segment" "$scan" "$work/keep.pcd" "$work/p.pcd" -depth_ratio 0
expect_fail "$bin/pcl_sq_segment" "$scan" "$work/keep.pcd"
expect_fail "$bin/pcl_sq_segment" "$scan" "$work/keep.pcd" "$work/p.pcd" -label_image "$scan"
echo "tools_segment: 1 passed, 0 failed"
