#!/usr/bin/env bash
# The human model (data/models/human.json) on the synthetic Kinect-scale people sets: regenerates the sets
# (pcl_sq_make_sets -sensor kinect -sets people_learn,people), learns the constraints from the ground-truth
# superquadrics of people_learn (pcl_sq_learn_model -gt_parts), checks that this reproduces the committed model
# (and, end to end, that learning from the segmentation reproduces data/models/human_segmented.json),
# recognises people (pcl_sq_recognize) in the 20 test scenes on their ground-truth parts with the committed model
# and with the default learning options, and, unless SEGMENTED=0, end to end: each test scan segmented with
# pcl_sq_segment -sensor kinect (-threshold 0.01 -smooth 3) -threads 1 (a few seconds a scan), then recognised
# on the segmented parts, and the constraints learned from the segmentation of the 40 learning scans
# (pcl_sq_learn_model -segmented) on both. Scores with scripts/evaluate_people.py; writes OUT/report.md.
# Segmentations already in OUT/seg and OUT/seg_learn are reused.
#
# Usage: scripts/evaluate_people.sh OUT        env: BUILD (default build), SEGMENTED (1), THREADS (scanner, 2),
#        RECOGNIZE_OPTIONS and LEARN_OPTIONS (extra options of every pcl_sq_recognize / pcl_sq_learn_model run),
#        the segmentation is pcl_sq_segment -sensor kinect (-threshold 0.01 -smooth 3); SEGMENT_THRESHOLD and
#        SEGMENT_SMOOTH override its -threshold and -smooth (0 = estimate / off), SEGMENT_OPTIONS adds options (e.g.
#        "-depth_prior 0") -- segmentations in OUT are reused whatever they are; REUSE_SETS=1 keeps existing sets in OUT/sets
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${BUILD:-$root/build}/tools"
out="${1:?usage: evaluate_people.sh OUT}"
model="$root/data/models/human.json"
mkdir -p "$out"
sets="$out/sets"
start=$(date +%s)
[ "${REUSE_SETS:-0}" = 1 ] && [ -s "$sets/people/scene20.people.json" ] && [ -s "$sets/people_learn/scene40.gt.json" ] ||
  "$bin/pcl_sq_make_sets" "$sets" -sensor kinect -sets people_learn,people -threads "${THREADS:-2}" > "$out/make_sets.log"
learn=("$sets"/people_learn/scene??.pcd)
# The committed model's options, and the tool's defaults (p_quantile 0.1) for comparison.
"$bin/pcl_sq_learn_model" "$model" "${learn[@]}" -gt_parts -p_quantile 0.02 ${LEARN_OPTIONS:-} -o "$out/learned_gt.json" > "$out/learned_gt.log" 2>&1
"$bin/pcl_sq_learn_model" "$model" "${learn[@]}" -gt_parts ${LEARN_OPTIONS:-} -o "$out/learned_gt_default.json" > "$out/learned_gt_default.log" 2>&1
same_model () { python3 "$root/scripts/same_model.py" "$1" "$2"; } # "yes" when they agree but for the description
same=$(same_model "$model" "$out/learned_gt.json")
same_seg="not run (SEGMENTED=0)"
summary=()
run_gt () { # name model
  local dir="$out/det_$1"; mkdir -p "$dir"
  for gt in "$sets"/people/scene??.gt.pcd; do
    local n; n="$(basename "$gt" .gt.pcd)"
    "$bin/pcl_sq_recognize" "$gt" "$2" -cloud "$sets/people/$n.pcd" ${RECOGNIZE_OPTIONS:-} -o "$dir/$n.det.json" > "$dir/$n.log" 2>&1
  done
  summary+=("| $1 | ground truth | $(python3 "$root/scripts/evaluate_people.py" "$sets/people" "$dir" gt -json "$dir/score.json") |")
}
run_gt committed "$model"
run_gt learned_default "$out/learned_gt_default.json"
if [ "${SEGMENTED:-1}" != 0 ]; then
  segment_options=(-sensor kinect)
  [ -z "${SEGMENT_THRESHOLD:-}" ] || segment_options+=(-threshold "$SEGMENT_THRESHOLD")
  [ -z "${SEGMENT_SMOOTH:-}" ] || segment_options+=(-smooth "$SEGMENT_SMOOTH")
  # shellcheck disable=SC2206 # SEGMENT_OPTIONS: extra options, word-split on purpose
  segment_options+=(${SEGMENT_OPTIONS:-})
  seg="$out/seg"; mkdir -p "$seg"
  for scan in "$sets"/people/scene??.pcd; do
    n="$(basename "$scan" .pcd)"
    [ -s "$seg/$n.parts.pcd" ] || "$bin/pcl_sq_segment" "$scan" "$seg/$n.labels.pcd" "$seg/$n.parts.pcd" \
        "${segment_options[@]}" -threads 1 > "$seg/$n.log" 2>&1
  done
  # Constraints learned from the segmentation of the learning scans (-segmented; default options).
  segl="$out/seg_learn"; mkdir -p "$segl"
  for scan in "${learn[@]}"; do
    n="$(basename "$scan" .pcd)"
    [ -s "$segl/$n.parts.pcd" ] || "$bin/pcl_sq_segment" "$scan" "$segl/$n.labels.pcd" "$segl/$n.parts.pcd" \
        "${segment_options[@]}" -threads 1 > "$segl/$n.log" 2>&1
  done
  # shellcheck disable=SC2086 # LEARN_OPTIONS / RECOGNIZE_OPTIONS: extra options, word-split on purpose
  "$bin/pcl_sq_learn_model" "$model" "${learn[@]}" -segmented "$segl" ${LEARN_OPTIONS:-} -o "$out/learned_seg.json" > "$out/learned_seg.log" 2>&1
  same_seg=$(same_model "$root/data/models/human_segmented.json" "$out/learned_seg.json")
  run_gt learned_seg "$out/learned_seg.json"
  for m in committed learned_default learned_seg; do
    mf="$model"; [ "$m" = committed ] || mf="$out/$m.json"; [ "$m" = learned_default ] && mf="$out/learned_gt_default.json"
    dir="$out/det_seg_$m"; mkdir -p "$dir"
    for parts in "$seg"/scene??.parts.pcd; do
      n="$(basename "$parts" .parts.pcd)"
      "$bin/pcl_sq_recognize" "$parts" "$mf" -cloud "$seg/$n.labels.pcd" ${RECOGNIZE_OPTIONS:-} -o "$dir/$n.det.json" > "$dir/$n.log" 2>&1
    done
    summary+=("| $m | segmented | $(python3 "$root/scripts/evaluate_people.py" "$sets/people" "$dir" segmented -json "$dir/score.json") |")
  done
  structure="Segmentation of the fully visible people (scripts/people_part_structure.py): $(python3 "$root/scripts/people_part_structure.py" "$sets/people" "$seg" 2>&1 || echo "failed")"
fi
{
  echo "# Human model on the synthetic people sets"
  echo
  echo "Model: data/models/human.json; learning set: $sets/people_learn (${#learn[@]} scans); test: $sets/people (20 scenes)."
  echo "Relearning with -gt_parts -p_quantile 0.02 reproduces the committed model: $same"
  echo "Relearning from the segmentation reproduces data/models/human_segmented.json: $same_seg"
  echo "P and P_c learned: committed $(grep -o '"min_real_matches": [0-9]*\|"min_connected_matches": [0-9]*' "$model" | tr '\n' ' '), default options $(grep -o '"min_real_matches": [0-9]*\|"min_connected_matches": [0-9]*' "$out/learned_gt_default.json" | tr '\n' ' ')$([ -s "$out/learned_seg.json" ] && echo ", learned from the segmentation $(grep -o '"min_real_matches": [0-9]*\|"min_connected_matches": [0-9]*' "$out/learned_seg.json" | tr '\n' ' ')")"
  echo
  echo "| model | parts | result |"
  echo "|---|---|---|"
  printf '%s\n' "${summary[@]}"
  echo
  [ -z "${structure:-}" ] || { echo "$structure"; echo; }
  echo "Elapsed: $(( $(date +%s) - start )) s"
} > "$out/report.md"
cat "$out/report.md"
[ "$same" = yes ]
