#!/usr/bin/env bash
# Learned constraints vs the paper's Table 3: learns the figurine's constraints (pcl_sq_learn_model) from half of
# the isolated benchmark set and runs recognition (pcl_sq_recognize) on the other half with data/models/figurine.json
# (Tables 3-4 unchanged) and with the learned models, on ground-truth parts and end to end (segmented), and
# writes OUT/report.md.
#
# Usage: scripts/compare_learned_model.sh OUT
# Split: scans are taken in name order; the odd viewpoints (view1, view3, view5, view7 of every pose) are learned
# from, the even ones (view2, view4, view6, view8) held out.
# Environment:
#   SETS_DIR   an existing pcl_sq_make_sets output with an isolated/ set (default: generated into OUT/sets)
#   LIMIT      at most this many scans of each half (default: all)
#   MODES      "gt_scan segmented" (default) or "gt_scan" (no segmentation: fast)
#   THREADS    threads of the tools (default 1: the machine is shared)
#   SWAP=1     learn from the even viewpoints and hold out the odd ones instead
#   CLUTTER=1  also recognise, on ground-truth parts, in the complex and negatives sets (generated beside the
#              isolated one unless SETS_DIR has them): none of their scans is learned from
#   LEARN_OPTIONS  extra pcl_sq_learn_model options for both learned models (e.g. "-min_P 5 -all_constraints")
#   RECOGNIZE_OPTIONS  extra pcl_sq_recognize options for every recognition (e.g. "-score_margin 0.5")
# Segmentations are kept in OUT/seg and reused when present (segmenting one 450 x 450 scan takes 5-20 s).
set -euo pipefail
command -v python3 > /dev/null || { echo "compare_learned_model.sh: needs python3" >&2; exit 1; }
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ $# -ge 1 ] || { echo "usage: $0 OUT" >&2; exit 1; }
out="$1"
bin="${PCL_SQ_BUILD_DIR:-$root/build}/tools"
threads="${THREADS:-1}"
export OMP_NUM_THREADS="$threads"
modes="${MODES:-gt_scan segmented}"
limit="${LIMIT:-100000}"
model="$root/data/models/figurine.json"
mkdir -p "$out"
sets="${SETS_DIR:-$out/sets}"
if [ ! -f "$sets/isolated/index.json" ]; then
  "$bin/pcl_sq_make_sets" "$sets" -sets isolated -models "$root/data/models" -threads "$threads" > "$out/make_sets.log"
fi
learn=(); test=()
k=0
for scan in "$sets"/isolated/*.pcd; do
  case "$scan" in *.gt.pcd) continue ;; esac
  if [ $(((k + ${SWAP:-0}) % 2)) -eq 0 ]; then
    [ "${#learn[@]}" -lt "$limit" ] && learn+=("$scan")
  else
    [ "${#test[@]}" -lt "$limit" ] && test+=("$scan")
  fi
  k=$((k + 1))
done
segmented=0
case " $modes " in *" segmented "*) segmented=1 ;; esac
if [ "$segmented" = 1 ]; then
  mkdir -p "$out/seg"
  for scan in "${learn[@]}" "${test[@]}"; do
    name="$(basename "$scan" .pcd)"
    [ -f "$out/seg/$name.parts.pcd" ] && [ -f "$out/seg/$name.labels.pcd" ] && continue
    "$bin/pcl_sq_segment" "$scan" "$out/seg/$name.labels.pcd" "$out/seg/$name.parts.pcd" -threads "$threads" \
      > "$out/seg/$name.log" 2>&1
  done
  echo "segmented ${#learn[@]} + ${#test[@]} scans" >&2
fi
models="table3"
cp "$model" "$out/table3.json"
"$bin/pcl_sq_learn_model" "$model" "${learn[@]}" -gt_parts -o "$out/learned_gt.json" ${LEARN_OPTIONS:-} \
  > "$out/learned_gt.log"
models="$models learned_gt"
if [ "$segmented" = 1 ]; then
  "$bin/pcl_sq_learn_model" "$model" "${learn[@]}" -segmented "$out/seg" -o "$out/learned_seg.json" ${LEARN_OPTIONS:-} \
    > "$out/learned_seg.log"
  models="$models learned_seg"
fi
printf '%s\n' "${learn[@]}" > "$out/learn_scans.txt"
printf '%s\n' "${test[@]}" > "$out/test_scans.txt"
for m in $models; do
  for mode in $modes; do
    dir="$out/results/$m/$mode"
    mkdir -p "$dir"
    for scan in "${test[@]}"; do
      name="$(basename "$scan" .pcd)"
      stem="${scan%.pcd}"
      if [ "$mode" = gt_scan ]; then
        scene="$stem.gt.pcd"; cloud="$scan"
      else
        scene="$out/seg/$name.parts.pcd"; cloud="$out/seg/$name.labels.pcd"
      fi
      # shellcheck disable=SC2086 # RECOGNIZE_OPTIONS: extra options, word-split on purpose
      "$bin/pcl_sq_recognize" "$scene" "$out/$m.json" -cloud "$cloud" -o "$dir/$name.det.json" -trace ${RECOGNIZE_OPTIONS:-} \
        > "$dir/$name.log.txt" 2> "$dir/$name.trace.txt"
    done
  done
done
clutter_sets=""
if [ "${CLUTTER:-0}" = 1 ]; then
  for set in complex negatives; do
    if [ ! -f "$sets/$set/index.json" ]; then
      "$bin/pcl_sq_make_sets" "$sets" -sets "$set" -models "$root/data/models" -threads "$threads" >> "$out/make_sets.log"
    fi
    for m in $models; do
      dir="$out/results/$m/gt_scan_$set"
      mkdir -p "$dir"
      for gt in "$sets/$set"/*.gt.pcd; do
        name="$(basename "$gt" .gt.pcd)"
        # shellcheck disable=SC2086
        "$bin/pcl_sq_recognize" "$gt" "$out/$m.json" -cloud "$sets/$set/$name.pcd" -o "$dir/$name.det.json" -trace ${RECOGNIZE_OPTIONS:-} \
          > "$dir/$name.log.txt" 2> "$dir/$name.trace.txt"
      done
    done
    clutter_sets="$clutter_sets $set"
  done
fi
CLUTTER_SETS="$clutter_sets" SETS_ROOT="$sets" python3 "$root/scripts/compare_learned_model.py" "$sets/isolated" "$out" "$models" "$modes" > "$out/report.md.tmp"
mv "$out/report.md.tmp" "$out/report.md"
echo "report: $out/report.md" >&2
