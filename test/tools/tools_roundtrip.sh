#!/usr/bin/env bash
# pcl_sq_sample then pcl_sq_fit: the fitted superquadric matches the sampled one; -surface and help work.
set -eu
bin="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
printf 'VERSION .7\nFIELDS x y z a1 a2 a3 e1 e2 phi theta psi label\nSIZE 4 4 4 4 4 4 4 4 4 4 4 4\nTYPE F F F F F F F F F F F U\nCOUNT 1 1 1 1 1 1 1 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 10 1 0.6 1.5 0.5 1.2 0.3 0.7 0.2 5\n4 0 10 0.5 0.5 0.5 1 1 0 0 0 6\n' > "$work/truth.pcd"
"$bin/pcl_sq_fit" -h | grep -q "default"
"$bin/pcl_sq_sample" -h | grep -q "default"
"$bin/pcl_sq_sample" "$work/truth.pcd" "$work/cloud.pcd" -points 2000 -noise 0.005 -seed 3
"$bin/pcl_sq_sample" "$work/truth.pcd" "$work/cloud2.pcd" -points 2000 -noise 0.005 -seed 3
cmp "$work/cloud.pcd" "$work/cloud2.pcd"   # same seed, same bytes
"$bin/pcl_sq_fit" "$work/cloud.pcd" "$work/fit.pcd" -label 5 -surface "$work/surface.pcd" | tee "$work/log.txt"
grep -q "a=(" "$work/log.txt"
# The fitted part: label 5; the volume of a=(1,0.6,1.5), e=(0.5,1.2) is 4.56.
vol=$(grep -o "volume [0-9.]*" "$work/log.txt" | awk '{print $2}')
awk -v v="$vol" 'BEGIN { exit !(v > 4.45 && v < 4.67) }' || { echo "volume $vol out of range"; exit 1; }
grep -a -q "^FIELDS x y z a1 a2 a3 e1 e2 phi theta psi label support fit_error model_type" "$work/fit.pcd"
grep -a -q "^FIELDS x y z" "$work/surface.pcd"
# One-sided view keeps about half the points and records the viewpoint as the sensor origin.
"$bin/pcl_sq_sample" "$work/truth.pcd" "$work/half.pcd" -points 1000 -view one-sided -viewpoint 0,0,0
grep -a -q "^VIEWPOINT 0 0 0" "$work/half.pcd"
pts=$(grep -a "^POINTS" "$work/half.pcd" | awk '{print $2}')
[ "$pts" -gt 700 ] && [ "$pts" -lt 1300 ] || { echo "one-sided kept $pts of 2000"; exit 1; }
echo "tools_roundtrip: 1 passed, 0 failed"
