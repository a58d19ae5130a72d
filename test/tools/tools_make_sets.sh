#!/usr/bin/env bash
# pcl_sq_make_sets: the 'simple' set regenerates with an index, organized 450x450 scans with labels, ground
# truth, and byte-identical output for the same seed whatever the thread count; bad options exit 1.
set -eu
bin="$1"; models="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$bin/pcl_sq_make_sets" -h | grep -q "default"
"$bin/pcl_sq_make_sets" "$work/a" -sets simple -models "$models" -threads 1 > /dev/null
"$bin/pcl_sq_make_sets" "$work/b" -sets simple -models "$models" -threads 2 > /dev/null
test -s "$work/a/simple/index.json"
n=$(grep -c '"scan"' "$work/a/simple/index.json")
[ "$n" -eq 4 ] || { echo "expected 4 scans, got $n"; exit 1; }
for f in "$work"/a/simple/*.pcd; do cmp "$f" "$work/b/simple/$(basename "$f")"; done
head -c 400 "$work/a/simple/h_object_view1.pcd" | grep -a -q "^FIELDS x y z label"
head -c 400 "$work/a/simple/h_object_view1.pcd" | grep -a -q "^WIDTH 450"
head -c 400 "$work/a/simple/h_object_view1.pcd" | grep -a -q "^HEIGHT 450"
grep -q '"h_object"' "$work/a/simple/h_object_view1.gt.json"
# Scene files are portable: they re-render with pcl_sq_synth to the same scan.
"$bin/pcl_sq_synth" "$work/a/simple/h_object_view1.scene.json" "$work/again.pcd" > /dev/null
cmp "$work/again.pcd" "$work/a/simple/h_object_view1.pcd"
rc=0; "$bin/pcl_sq_make_sets" "$work/c" -sets nonsense > /dev/null 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { echo "unknown set: exit $rc"; exit 1; }
rc=0; "$bin/pcl_sq_make_sets" "$work/c" -realism weird > /dev/null 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { echo "bad realism: exit $rc"; exit 1; }
rc=0; "$bin/pcl_sq_make_sets" "$work/c" -sensor sonar > /dev/null 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { echo "bad sensor: exit $rc"; exit 1; }
rc=0; "$bin/pcl_sq_make_sets" "$work/c" -sensor kinect -sets simple > /dev/null 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { echo "kinect with a millimetre set: exit $rc"; exit 1; }
"$bin/pcl_sq_make_sets" -h | grep -q -- "-sensor"
echo "tools_make_sets: 1 passed, 0 failed"
