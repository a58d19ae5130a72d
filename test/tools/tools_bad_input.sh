#!/usr/bin/env bash
# Bad input to the pcl_sq_* tools: every case must end with exit status 1 and an error message, within a time
# bound, and must leave an existing output file untouched.
set -u
bin="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
pass=0

header() { # fields count
  printf 'VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH %s\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %s\nDATA ascii\n' "$1" "$1"
}
header 0 > "$work/empty.pcd"
{ header 20; for i in $(seq 20); do echo "nan nan nan"; done; } > "$work/allnan.pcd"
{ header 5; for i in $(seq 5); do echo "$i 0 1"; done; } > "$work/five.pcd"
{ header 100; for i in $(seq 100); do echo "$i 1 1"; done; } > "$work/collinear.pcd"
{ header 100; for i in $(seq 50); do echo "$i 1 1"; done; } > "$work/short.pcd"
# 200 points on a sphere of radius 1 centred 5 in front of the sensor: fittable, so that only the option can fail.
{ header 200; awk 'BEGIN { for (i = 0; i < 200; i++) { z = 1 - (2 * i + 1) / 200; r = sqrt (1 - z * z); a = i * 2.39996;
  printf "%.6f %.6f %.6f\n", r * cos (a), r * sin (a), 5 + z } }'; } > "$work/sphere.pcd"
printf 'garbage\x00\x01\x02 not a pcd\n' > "$work/garbage.pcd"
printf 'VERSION .7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n' > "$work/noxyz.pcd"
printf 'VERSION .7\nFIELDS x y z a1 a2 a3 e1 e2 phi theta psi\nSIZE 4 4 4 4 4 4 4 4 4 4 4\nTYPE F F F F F F F F F F F\nCOUNT 1 1 1 1 1 1 1 1 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n0 0 0 1 nan 1 1 1 0 0 0\n' > "$work/nan_sq.pcd"
printf 'VERSION .7\nFIELDS x y z a1 a2 a3 e1 e2 phi theta psi\nSIZE 4 4 4 4 4 4 4 4 4 4 4\nTYPE F F F F F F F F F F F\nCOUNT 1 1 1 1 1 1 1 1 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n0 0 0 1 1 1 1 1 0 0 0\n' > "$work/good_sq.pcd"
echo "precious" > "$work/existing_out.pcd"

expect_fail() { # description, command...
  local what="$1"; shift
  local out rc
  out=$(timeout 60 "$@" 2>&1); rc=$?
  if [ "$rc" -ne 1 ]; then
    echo "FAIL: $what: exit status $rc (want 1)"; echo "$out" | tail -5; failures=$((failures+1)); return
  fi
  if ! echo "$out" | grep -qi "error\|usage"; then
    echo "FAIL: $what: no error message"; failures=$((failures+1)); return
  fi
  if [ "$(cat "$work/existing_out.pcd")" != "precious" ]; then
    echo "FAIL: $what: clobbered the existing output"; failures=$((failures+1)); echo precious > "$work/existing_out.pcd"; return
  fi
  pass=$((pass+1))
}

fit="$bin/pcl_sq_fit"; sample="$bin/pcl_sq_sample"
expect_fail "fit: no arguments" "$fit"
expect_fail "fit: missing input" "$fit" "$work/nope.pcd" "$work/existing_out.pcd"
expect_fail "fit: garbage PCD" "$fit" "$work/garbage.pcd" "$work/existing_out.pcd"
expect_fail "fit: truncated PCD" "$fit" "$work/short.pcd" "$work/existing_out.pcd"
expect_fail "fit: empty cloud" "$fit" "$work/empty.pcd" "$work/existing_out.pcd"
expect_fail "fit: all-NaN cloud" "$fit" "$work/allnan.pcd" "$work/existing_out.pcd"
expect_fail "fit: too few points" "$fit" "$work/five.pcd" "$work/existing_out.pcd"
expect_fail "fit: no x y z fields" "$fit" "$work/noxyz.pcd" "$work/existing_out.pcd"
expect_fail "fit: collinear points" "$fit" "$work/collinear.pcd" "$work/existing_out.pcd"
expect_fail "fit: output is the input" "$fit" "$work/five.pcd" "$work/five.pcd"
expect_fail "fit: negative -emin" "$fit" "$work/collinear.pcd" "$work/existing_out.pcd" -emin -1
expect_fail "fit: zero iterations" "$fit" "$work/collinear.pcd" "$work/existing_out.pcd" -iterations 0
if ! "$fit" "$work/sphere.pcd" "$work/sphere_sq.pcd" -cost approx -depth_prior 1 > /dev/null 2>&1; then
  echo "FAIL: fit: the sphere with -cost approx -depth_prior 1 was not fitted"; failures=$((failures+1))
fi
expect_fail "fit: -depth_prior with the Solina-Bajcsy cost" "$fit" "$work/sphere.pcd" "$work/existing_out.pcd" -depth_prior 1
expect_fail "fit: negative -depth_prior" "$fit" "$work/sphere.pcd" "$work/existing_out.pcd" -cost approx -depth_prior -2
expect_fail "fit: huge iterations" "$fit" "$work/collinear.pcd" "$work/existing_out.pcd" -iterations 1000000000
expect_fail "fit: -label without label field" "$fit" "$work/collinear.pcd" "$work/existing_out.pcd" -label 3
expect_fail "fit: bad -cost" "$fit" "$work/collinear.pcd" "$work/existing_out.pcd" -cost foo
expect_fail "sample: no arguments" "$sample"
expect_fail "sample: plain cloud as sq.pcd" "$sample" "$work/five.pcd" "$work/existing_out.pcd"
expect_fail "sample: NaN superquadric" "$sample" "$work/nan_sq.pcd" "$work/existing_out.pcd"
expect_fail "sample: garbage" "$sample" "$work/garbage.pcd" "$work/existing_out.pcd"
expect_fail "sample: output is the input" "$sample" "$work/good_sq.pcd" "$work/good_sq.pcd"
expect_fail "sample: negative noise" "$sample" "$work/good_sq.pcd" "$work/existing_out.pcd" -noise -1
expect_fail "sample: outliers >= 0.95" "$sample" "$work/good_sq.pcd" "$work/existing_out.pcd" -outliers 0.99
expect_fail "sample: zero points" "$sample" "$work/good_sq.pcd" "$work/existing_out.pcd" -points 0
expect_fail "sample: bad view" "$sample" "$work/good_sq.pcd" "$work/existing_out.pcd" -view sideways
echo "tools_bad_input: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
