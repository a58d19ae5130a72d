#!/usr/bin/env bash
# Recognition experiments: regenerates the benchmark sets (scripts/make_benchmark_sets.sh -> out/benchmark_sets),
# runs pcl_sq_recognize with data/models/figurine.json (h_object.json for the simple set) on every scan's ground-truth superquadric set (verification
# on the superquadrics' surfaces, and on the labelled scan), and writes out/experiments/report.md (the analogue of
# Table 5 of Krivic & Solina 2004). Usage: scripts/run_experiments.sh [-segmented] [-learned] [out_dir]   (about
# 1.5 minutes on 2 cores; -segmented adds a mode that segments every raw scan first (pcl_sq_recognize scan.pcd ...),
# about 10 minutes more; -learned adds the mode segmented_learned, about 10 minutes more: as the paper set Table 3
# "on the basis of thirty superquadric reconstructions", the figurine's constraints are learned
# (pcl_sq_learn_model -segmented -margin 0.4 -score_margin 0.5 -open_joint 3) from the segmentations of a separate learning set (pcl_sq_make_sets -sets
# isolated -seed 7: other orientations and part deformations, the same seven postures; out_dir/learning_set) and
# every raw scan of the isolated, complex and negatives sets is segmented (out_dir/segmentations) and searched
# with that model, out_dir/figurine_learned.json. PIPELINE selects the learned mode's segmentation and recognition
# (docs/recognition.md#held-out-sets): plain (the default and the only one) segments and recognises with the tools' defaults and
# learns with "-up_axis 1 -p_quantile 0.05" (the up axis to the support plane, P at the 5% quantile; relearning gives
# data/models/figurine_segmented.json, the demo's model). Environment: RECOGNIZE_OPTIONS, extra options of every
# pcl_sq_recognize run; LEARN_OPTIONS, of pcl_sq_learn_model; SEGMENT_OPTIONS, of the pcl_sq_segment runs of the
# learned mode (in place of the pipeline's); FIGURINE_LEARN_OPTIONS, the figurine learning's margins (default
# "-margin 0.4 -score_margin 0.5 -open_joint 3", the committed models'; "" = the learner's defaults); SETS_SEED, the benchmark sets' base seed (pcl_sq_make_sets -seed; default
# 2004, the sets of out/benchmark_sets; another seed makes out/benchmark_sets_seedS, a held-out set of the same kind:
# other poses' deformations, viewpoints, clutter and scenes).
# The report also has Table 1's analogue (model parts, scene parts, objects, recognition time per set) and, as the
# paper's Figs. 9-11, the last mode's figures: the scans recognition_report.py --pick-figures chooses (a simple scene,
# a single figurine and a complex scene recognised, a miss, a false positive), recognised again with -render
# -render_steps 1 into out_dir/figures (the same detections, checked; without a display or xvfb-run the report says
# that no figure was rendered).
set -euo pipefail
command -v python3 > /dev/null || { echo "run_experiments.sh: the report needs python3 (apt-get install python3)" >&2; exit 1; }
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
modes="gt_surface gt_scan"
learned=0
while [ $# -gt 0 ]; do
  case "$1" in
    -segmented) modes="$modes segmented" ;;
    -learned) learned=1 ;;
    *) break ;;
  esac
  shift
done
out="${1:-$root/out/experiments}"
# shellcheck source=scripts/pipelines.sh
. "$root/scripts/pipelines.sh"
pipeline_options "${PIPELINE:-plain}" ||
  { echo "run_experiments.sh: PIPELINE must be plain, not '$PIPELINE'" >&2; exit 1; }
reference_model="$root/data/models/$pipeline_model"
sets="$root/out/benchmark_sets"
seed_option=()
if [ -n "${SETS_SEED:-}" ] && [ "$SETS_SEED" != 2004 ]; then
  sets="$root/out/benchmark_sets_seed$SETS_SEED"
  seed_option=(-seed "$SETS_SEED")
fi
bash "$root/scripts/make_benchmark_sets.sh" "$sets" "${seed_option[@]}" > /dev/null
tool="${PCL_SQ_BUILD_DIR:-$root/build}/tools/pcl_sq_recognize"
# recognise BASE SCENE MODEL [options...]: one pcl_sq_recognize run; detections, log, trace and time beside BASE.
recognise() {
  local base="$1" scene="$2" model="$3" start
  shift 3
  start=$(date +%s%N)
  # shellcheck disable=SC2086 # RECOGNIZE_OPTIONS: extra options, word-split on purpose
  "$tool" "$scene" "$model" -o "$base.det.json" -trace "$@" ${RECOGNIZE_OPTIONS:-} > "$base.log.txt" 2> "$base.trace.txt"
  echo "$(( ($(date +%s%N) - start) / 1000000 )) ms" > "$base.time.txt"
}
# model_for SET FIGURINE_MODEL: the simple set is searched with the H-object, the others with the figurine model.
model_for() { if [ "$1" = simple ]; then echo "$root/data/models/h_object.json"; else echo "$2"; fi; }
# mode_scan MODE SET NAME: sets scan_args to one scan's pcl_sq_recognize arguments in MODE (scene, model, options).
mode_scan() {
  local mode="$1" set="$2" name="$3" seg="$out/segmentations/$2"
  case "$mode" in
    gt_surface) scan_args=("$sets/$set/$name.gt.pcd" "$(model_for "$set" "$root/data/models/figurine.json")") ;;
    gt_scan) scan_args=("$sets/$set/$name.gt.pcd" "$(model_for "$set" "$root/data/models/figurine.json")"
                        -cloud "$sets/$set/$name.pcd") ;;
    segmented) scan_args=("$sets/$set/$name.pcd" "$(model_for "$set" "$root/data/models/figurine.json")") ;;
    segmented_learned)
      # shellcheck disable=SC2206 # the pipeline's options, word-split on purpose
      scan_args=("$seg/$name.parts.pcd" "$(model_for "$set" "$out/figurine_learned.json")"
                 -cloud "$seg/$name.labels.pcd" $pipeline_recognize) ;;
  esac
}
for mode in $modes; do
  for set in isolated complex negatives simple; do
    mkdir -p "$out/$mode/$set"
    for gt in "$sets/$set"/*.gt.pcd; do
      name="$(basename "$gt" .gt.pcd)"
      mode_scan "$mode" "$set" "$name"
      recognise "$out/$mode/$set/$name" "${scan_args[@]}"
    done
    echo "$mode/$set done" >&2
  done
done
if [ "$learned" = 1 ]; then
  bin="${PCL_SQ_BUILD_DIR:-$root/build}/tools"
  learning="$out/learning_set"
  # Everything is made again on every run (nothing stale from an older build).
  rm -rf "$learning" "$out/segmentations" "$out/segmented_learned"
  "$bin/pcl_sq_make_sets" "$learning" -sets isolated -seed 7 -models "$root/data/models" > "$out/learning_set.log"
  segment() { # scan out_dir: pcl_sq_segment with the pipeline's options
    local name; name="$(basename "$1" .pcd)"
    mkdir -p "$2"
    # shellcheck disable=SC2086 # SEGMENT_OPTIONS: extra options, word-split on purpose
    "$bin/pcl_sq_segment" "$1" "$2/$name.labels.pcd" "$2/$name.parts.pcd" ${SEGMENT_OPTIONS-$pipeline_segment} > "$2/$name.segment.log" 2>&1
  }
  learn_scans=()
  for scan in "$learning"/isolated/*.pcd; do
    case "$scan" in *.gt.pcd) continue ;; esac
    segment "$scan" "$learning/segmentations"
    learn_scans+=("$scan")
  done
  # shellcheck disable=SC2086 # LEARN_OPTIONS: extra options, word-split on purpose
  # FIGURINE_LEARN_OPTIONS: the committed model's margins and open joints (docs/recognition.md#score-threshold, #open-joints) unless set (empty: the
  # learner's defaults, margin 0.2, no score margin, no open-joint check).
  # shellcheck disable=SC2086 # word-split on purpose
  "$bin/pcl_sq_learn_model" "$root/data/models/figurine.json" "${learn_scans[@]}" -segmented "$learning/segmentations" \
    ${FIGURINE_LEARN_OPTIONS--margin 0.4 -score_margin 0.5 -open_joint 3} $pipeline_learn ${LEARN_OPTIONS:-} \
    -o "$out/figurine_learned.json" > "$out/figurine_learned.log"
  echo "learned $out/figurine_learned.json from ${#learn_scans[@]} scans" >&2
  # Without LEARN_OPTIONS and SEGMENT_OPTIONS this is the pipeline's committed model.
  same="$(python3 "$root/scripts/same_model.py" "$reference_model" "$out/figurine_learned.json")"
  echo "relearning reproduces data/models/$(basename "$reference_model"): $same" | tee "$out/figurine_learned.check" >&2
  for set in isolated complex negatives simple; do
    mkdir -p "$out/segmented_learned/$set"
    for gt in "$sets/$set"/*.gt.pcd; do
      name="$(basename "$gt" .gt.pcd)"
      segment "$sets/$set/$name.pcd" "$out/segmentations/$set"
      mode_scan segmented_learned "$set" "$name"
      recognise "$out/segmented_learned/$set/$name" "${scan_args[@]}"
    done
    echo "segmented_learned/$set done" >&2
  done
  # The learned mode's pipeline, for the report (each tool's extra options; RECOGNIZE_OPTIONS go to every mode).
  # shellcheck disable=SC2086 # word-split on purpose: one space between options
  echo "PIPELINE=${PIPELINE:-plain}:" "pcl_sq_segment" ${SEGMENT_OPTIONS-$pipeline_segment} ";" "pcl_sq_learn_model" \
    $pipeline_learn ${LEARN_OPTIONS:-} ";" "pcl_sq_recognize" $pipeline_recognize ${RECOGNIZE_OPTIONS:-} |
    sed 's/ ;/;/g' > "$out/segmented_learned/pipeline.txt"
  modes="$modes segmented_learned"
fi
# The figures (the paper's Figs. 9-11) from the last mode: the scans recognition_report.py picks, recognised again with
# -render F.png -render_steps 1 into out_dir/figures (the same detections: the run is deterministic, and checked).
figure_mode="${modes##* }"
rm -rf "$out/figures"
mkdir -p "$out/figures"
python3 "$root/scripts/recognition_report.py" --pick-figures "$sets" "$out" "$figure_mode" > "$out/figures/figures.txt"
while read -r key mode set name; do
  mode_scan "$mode" "$set" "$name"
  if ! recognise "$out/figures/$key" "${scan_args[@]}" -render "$out/figures/$key.png" -render_steps 1; then
    cat "$out/figures/$key.log.txt" >> "$out/figures/render.log"
    echo "run_experiments.sh: figure $key ($mode/$set/$name) not rendered (see $out/figures/render.log)" >&2
  elif ! cmp -s "$out/figures/$key.det.json" "$out/$mode/$set/$name.det.json"; then
    echo "run_experiments.sh: figure $key: the detections differ from $out/$mode/$set/$name.det.json" >&2
    exit 1
  fi
done < "$out/figures/figures.txt"
echo "figures: $(wc -l < "$out/figures/figures.txt") scans of $figure_mode in $out/figures" >&2
# shellcheck disable=SC2086 # the modes, word-split on purpose
python3 "$root/scripts/recognition_report.py" "$sets" "$out" $modes > "$out/report.md.tmp"
mv "$out/report.md.tmp" "$out/report.md"
echo "report: $out/report.md"
