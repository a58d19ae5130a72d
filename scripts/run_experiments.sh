#!/usr/bin/env bash
# Recognition experiments: regenerates the benchmark sets (scripts/make_benchmark_sets.sh -> out/benchmark_sets),
# runs pcl_sq_recognize with data/models/figurine.json (h_object.json for the simple set) on every scan's ground-truth superquadric set (verification
# on the superquadrics' surfaces, and on the labelled scan), and writes out/experiments/report.md (the analogue of
# Table 5 of Krivic & Solina 2004). Usage: scripts/run_experiments.sh [-segmented] [out_dir]   (about 1.5 minutes
# on 2 cores; -segmented adds a mode that segments every raw scan first (pcl_sq_recognize scan.pcd ...), about
# 10 minutes more).
set -euo pipefail
command -v python3 > /dev/null || { echo "run_experiments.sh: the report needs python3 (apt-get install python3)" >&2; exit 1; }
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
modes="gt_surface gt_scan"
if [ "${1:-}" = -segmented ]; then
  modes="$modes segmented"
  shift
fi
out="${1:-$root/out/experiments}"
sets="$root/out/benchmark_sets"
bash "$root/scripts/make_benchmark_sets.sh" "$sets" > /dev/null
tool="${PCL_SQ_BUILD_DIR:-$root/build}/tools/pcl_sq_recognize"
for mode in $modes; do
  for set in isolated complex negatives simple; do
    model="$root/data/models/figurine.json"
    [ "$set" = simple ] && model="$root/data/models/h_object.json"
    mkdir -p "$out/$mode/$set"
    for gt in "$sets/$set"/*.gt.pcd; do
      name="$(basename "$gt" .gt.pcd)"
      base="$out/$mode/$set/$name"
      extra=()
      [ "$mode" = gt_scan ] && extra=(-cloud "$sets/$set/$name.pcd")
      scene="$gt"
      [ "$mode" = segmented ] && scene="$sets/$set/$name.pcd"
      start=$(date +%s%N)
      "$tool" "$scene" "$model" -o "$base.det.json" -trace "${extra[@]}" > "$base.log.txt" 2> "$base.trace.txt"
      echo "$(( ($(date +%s%N) - start) / 1000000 )) ms" > "$base.time.txt"
    done
    echo "$mode/$set done" >&2
  done
done
python3 "$root/scripts/recognition_report.py" "$sets" "$out" $modes > "$out/report.md.tmp"
mv "$out/report.md.tmp" "$out/report.md"
echo "report: $out/report.md"
