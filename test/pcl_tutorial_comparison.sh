#!/usr/bin/env bash
# scripts/compare_pcl_tutorial.sh on PCL's correspondence-grouping tutorial data (../shared/data/real/pcl beside
# the checkout); skipped (77) when the data is absent. Checks: the report is written; the tutorial's pipeline
# (SHOT + geometric consistency) finds an instance; pcl_sq_recognize finds the carton with the one-part model made
# from the fitted model cloud; the two centres agree within 3 cm and the long axes within 15 degrees.
#   pcl_tutorial_comparison.sh <source dir> <build dir>
set -euo pipefail
src="$1"; build="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rc=0
PCL_SQ_BUILD_DIR="$build" bash "$src/scripts/compare_pcl_tutorial.sh" "$work/out" || rc=$?
[ "$rc" -eq 77 ] && exit 77
[ "$rc" -eq 0 ] || { echo "FAIL: compare_pcl_tutorial.sh exited with $rc"; exit 1; }
for f in report.md summary.json detections.json poses.json milk_carton.json; do
  [ -s "$work/out/$f" ] || { echo "FAIL: $f not written"; exit 1; }
done
python3 - "$work/out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
fail = []
if not s["baseline_found"]:
    fail.append("the baseline found no instance")
if not s["ours_found"]:
    fail.append("pcl_sq_recognize found no carton")
if s["baseline_found"] and s["ours_found"]:
    if s["centre_distance_cm"] > 3.0:
        fail.append("centres %.2f cm apart (> 3 cm)" % s["centre_distance_cm"])
    if s["long_axis_angle_deg"] > 15.0:
        fail.append("long axes %.1f degrees apart (> 15)" % s["long_axis_angle_deg"])
print(json.dumps(s, indent=1))
if fail:
    print("FAIL: " + "; ".join(fail))
    sys.exit(1)
print("pcl_tutorial_comparison: ok")
PY
