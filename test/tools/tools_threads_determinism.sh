#!/usr/bin/env bash
# Determinism across thread counts: the same input and options give byte-identical outputs with 1 and with 2
# OpenMP threads (OMP_NUM_THREADS, and -threads where a tool has it) for the tools not already covered
# elsewhere (pcl_sq_segment -threads: tools_segment; pcl_sq_make_sets: tools_make_sets): pcl_sq_fit (plain,
# robust, by label, with -surface), pcl_sq_sample, pcl_sq_synth and pcl_sq_evaluate_segmentation -json, plus
# pcl_sq_segment through OMP_NUM_THREADS alone on a small scan; pcl_sq_fit -cost approx (the segmenter's final
# fit) and pcl_sq_evaluate_segmentation -parts; and, where ../shared/data/real/pcl holds the PCL tutorial's files,
# the correspondence-grouping baseline (its JSON without the timings).
#   tools_threads_determinism.sh <tools dir> <data dir>
set -eu
bin="$1"; data="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cloud="$data/clouds/superellipsoid_one_sided.pcd"
scan="$data/scans/simple_h_object_view1.pcd"
checked=0

# same <name> <command with @OUT@ for the output prefix...>: runs it with 1 and with 2 threads, compares outputs.
same () {
  local name="$1"; shift
  local n
  for n in 1 2; do
    mkdir -p "$work/$name.$n"
    local args=() a
    for a in "$@"; do args+=("${a//@OUT@/$work/$name.$n}"); args=("${args[@]//@N@/$n}"); done
    OMP_NUM_THREADS=$n "${args[@]}" > "$work/$name.$n.log" 2>&1 || { echo "FAIL: $name ($n threads) failed:";
                                                                    tail -5 "$work/$name.$n.log"; exit 1; }
  done
  local files
  files=$(cd "$work/$name.1" && ls)
  [ -n "$files" ] || { echo "FAIL: $name wrote nothing"; exit 1; }
  for f in $files; do
    cmp "$work/$name.1/$f" "$work/$name.2/$f" || { echo "FAIL: $name: $f differs between 1 and 2 threads"; exit 1; }
    checked=$((checked + 1))
  done
}

same fit "$bin/pcl_sq_fit" "$cloud" @OUT@/sq.pcd -surface @OUT@/surface.pcd
same fit_robust "$bin/pcl_sq_fit" "$cloud" @OUT@/sq.pcd -robust -surface @OUT@/surface.pcd
same fit_label "$bin/pcl_sq_fit" "$scan" @OUT@/sq.pcd -robust -label 2
same sample "$bin/pcl_sq_sample" "$data/clouds/superellipsoid_truth.pcd" @OUT@/cloud.pcd -points 5000 -view one-sided \
  -noise 0.001 -outliers 0.2 -seed 5
same synth "$bin/pcl_sq_synth" "$data/scenes/table_primitives.json" @OUT@/scan.pcd -gt @OUT@/gt.pcd \
  -gt_json @OUT@/gt.json -threads @N@
# pcl_sq_segment on a small organized scan (120 x 90 of the table scene), threads from OMP_NUM_THREADS only.
sed 's/"width": 450, "height": 450/"width": 120, "height": 90/' "$data/scenes/table_primitives.json" \
  > "$work/small_scene.json"
grep -q '"width": 120' "$work/small_scene.json"
"$bin/pcl_sq_synth" "$work/small_scene.json" "$work/small.pcd" > /dev/null 2>&1
same segment "$bin/pcl_sq_segment" "$work/small.pcd" @OUT@/labels.pcd @OUT@/parts.pcd
same evaluate "$bin/pcl_sq_evaluate_segmentation" "$work/small.pcd" "$work/segment.1/labels.pcd" -json @OUT@/eval.json \
  -gt_map div1
same fit_approx "$bin/pcl_sq_fit" "$scan" @OUT@/sq.pcd -cost approx -label 2
"$bin/pcl_sq_synth" "$work/small_scene.json" "$work/small_gt.pcd" -gt "$work/small_gt_parts.pcd" > /dev/null 2>&1
same evaluate_parts "$bin/pcl_sq_evaluate_segmentation" "$work/small_gt.pcd" "$work/segment.1/labels.pcd" \
  -parts "$work/segment.1/parts.pcd" -gt_parts "$work/small_gt_parts.pcd" -json @OUT@/eval.json
tutorial="$data/../../shared/data/real/pcl"
if [ -f "$tutorial/milk_model.pcd" ] && [ -f "$tutorial/milk_cartoon_all_small_clorox.pcd" ] && command -v python3 > /dev/null
then
  for n in 1 2; do
    "$bin/pcl_sq_correspondence_grouping" "$tutorial/milk_model.pcd" "$tutorial/milk_cartoon_all_small_clorox.pcd" \
      -o "$work/cg.$n.json" -threads $n > "$work/cg.$n.log" 2>&1 || { echo "FAIL: correspondence grouping ($n threads)";
                                                                     tail -5 "$work/cg.$n.log"; exit 1; }
  done
  python3 - "$work/cg.1.json" "$work/cg.2.json" <<'PY' || { echo "FAIL: correspondence grouping differs between 1 and 2 threads"; exit 1; }
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
for d in (a, b):
    d.pop("timings_ms", None)
sys.exit(0 if a == b and a.get("instances") else 1)
PY
  checked=$((checked + 1))
else
  echo "(the PCL tutorial's files are not in $tutorial: correspondence grouping not checked)"
fi
echo "tools_threads_determinism: $checked outputs byte-identical with 1 and 2 threads"
