#!/usr/bin/env bash
# Segments every scan of a benchmark set (pcl_sq_make_sets output, or any folder of X.pcd + X.gt.pcd... pairs:
# the ground-truth labels are the scan's own 'label' field) and scores it with Hoover's metrics.
# Usage: scripts/evaluate_segmentation_set.sh SET_DIR OUT_DIR [pcl_sq_segment options...]
# Environment: MIN_SIZE (ground-truth regions under it are ignored, default 200), T (default 0.8),
#              LIMIT (at most this many scans), STRIDE (every STRIDE-th scan),
#              MERGE_COAXIAL=1 (score ground-truth parts that join into one straight tube of one cross-section as one
#              region: scripts/coaxial_part_groups.py on X.gt.json, pcl_sq_evaluate_segmentation -merge; a line before
#              the total then says how many regions, scored part by part, lie in such tubes: the most any segmenter
#              that gives a straight tube one part can get right part by part).
# Prints one line per scan and a total: ground-truth regions, correct detections, over, under, missed, seconds.
# Where the set has X.gt.pcd (the ground-truth superquadrics) and no -merge is asked for, the line before the total
# gives the volumes of the recovered superquadrics over the true ones, over every correct detection
# (pcl_sq_evaluate_segmentation -parts -gt_parts; per scan in OUT_DIR/X.evaluate.json).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${PCL_SQ_BUILD_DIR:-$root/build}/tools"
set_dir="$1"; out="$2"; shift 2
mkdir -p "$out"
min_size="${MIN_SIZE:-200}"; tol="${T:-0.8}"; limit="${LIMIT:-100000}"; stride="${STRIDE:-1}"
printf '%-28s %5s %7s %5s %5s %6s %6s %7s\n' scan gt correct over under missed noise seconds
jsons=(); tubes=(); tg=0; tc=0; to=0; tu=0; tm=0; tn=0; ts=0; count=0; k=0
for scan in "$set_dir"/*.pcd; do
  case "$scan" in *.gt.pcd) continue ;; esac
  k=$((k + 1))
  [ $(( (k - 1) % stride )) -eq 0 ] || continue
  [ "$count" -lt "$limit" ] || break
  name="$(basename "$scan" .pcd)"
  start=$(date +%s.%N)
  "$bin/pcl_sq_segment" "$scan" "$out/$name.labels.pcd" "$out/$name.parts.pcd" "$@" > "$out/$name.segment.log" 2>&1
  end=$(date +%s.%N)
  merge=none
  if [ "${MERGE_COAXIAL:-0}" = 1 ] && [ -f "$set_dir/$name.gt.json" ]; then
    merge="$(python3 "$root/scripts/coaxial_part_groups.py" "$set_dir/$name.gt.json")"
  fi
  shapes=()
  if [ "$merge" = none ] && [ -f "$set_dir/$name.gt.pcd" ]; then
    shapes=(-parts "$out/$name.parts.pcd" -gt_parts "$set_dir/$name.gt.pcd" -json "$out/$name.evaluate.json")
    rm -f "$out/$name.evaluate.json"; jsons+=("$out/$name.evaluate.json")
  fi
  line=$("$bin/pcl_sq_evaluate_segmentation" "$scan" "$out/$name.labels.pcd" -T "$tol" -min_size "$min_size" \
         -merge "$merge" "${shapes[@]}" 2> "$out/$name.evaluate.log" | tail -1)
  if [ "$merge" != none ]; then # the same scan scored part by part, for the bound below
    "$bin/pcl_sq_evaluate_segmentation" "$scan" "$out/$name.labels.pcd" -T "$tol" -min_size "$min_size" \
      -json "$out/$name.unmerged.json" > /dev/null 2>&1 && tubes+=("$out/$name.unmerged.json" "$merge")
  fi
  read -r g c o u m n <<< "$(echo "$line" | sed -E 's/.*gt ([0-9]+), machine [0-9]+, correct ([0-9]+), over ([0-9]+), under ([0-9]+), missed ([0-9]+), noise ([0-9]+).*/\1 \2 \3 \4 \5 \6/')"
  secs=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')
  printf '%-28s %5d %7d %5d %5d %6d %6d %7.2f\n' "$name" "$g" "$c" "$o" "$u" "$m" "$n" "$secs"
  tg=$((tg + g)); tc=$((tc + c)); to=$((to + o)); tu=$((tu + u)); tm=$((tm + m)); tn=$((tn + n))
  ts=$(awk -v a="$ts" -v b="$secs" 'BEGIN { printf "%.3f", a + b }'); count=$((count + 1))
done
[ "${#jsons[@]}" -eq 0 ] || python3 - "${jsons[@]}" <<'PY'
import json, math, os, sys
ratios = sorted(r["volume_ratio"] for f in sys.argv[1:] if os.path.exists(f)
                for r in json.load(open(f)).get("part_shapes", []))
if ratios:
    q = lambda p: ratios[max(0, math.ceil(len(ratios) * p) - 1)]
    print("part shapes: %d correct superquadric detections; volume / true volume median %.2f (10%%: %.2f, 90%%: %.2f)"
          % (len(ratios), q(0.5), q(0.1), q(0.9)))
PY
# With MERGE_COAXIAL=1: how many ground-truth regions (part by part) lie in a straight tube with another region, and
# so the most a segmenter that gives such a tube one part can get right part by part.
[ "${#tubes[@]}" -eq 0 ] || python3 - "${tubes[@]}" <<'PY'
import json, sys
args = sys.argv[1:]; regions = members = 0
for path, merge in zip(args[0::2], args[1::2]):
    labels = {r["label"] for r in json.load(open(path))["gt"]}
    regions += len(labels)
    for group in merge.split(","):
        inside = [int(x) for x in group.split("+") if int(x) in labels]
        members += len(inside) if len(inside) >= 2 else 0
print("part by part: %d of %d regions lie in straight tubes of two or more; at most %d (%.1f%%) correct"
      % (members, regions, regions - members, 100.0 * (regions - members) / max(regions, 1)))
PY
awk -v n="$count" -v g="$tg" -v c="$tc" -v o="$to" -v u="$tu" -v m="$tm" -v x="$tn" -v s="$ts" 'BEGIN {
  printf "total %d scans: gt %d, correct %d (%.1f%%), over %d, under %d, missed %d, noise %d, %.2f s per scan\n",
         n, g, c, (g > 0 ? 100 * c / g : 0), o, u, m, x, (n > 0 ? s / n : 0) }'
