#!/usr/bin/env bash
# pcl_sq_recognize -render: a PNG of the scene with the recognised model parts, from a superquadric set alone
# (points sampled on the scene parts) and with the labelled scan; the detections are written either way.
# -render_steps 1 adds F.parts.png and F.selected.png (the paper's panels) and leaves F.png as it is; with no detection
# the selected and verification panels are the bare scan, framed on the scene parts; -render_steps other than 0 or 1, or without -render, exits 1 writing nothing.
set -eu
bin="$1"; data="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
if [ -z "${DISPLAY:-}" ] && ! command -v xvfb-run > /dev/null 2>&1; then
  echo "no display and no xvfb-run: skipped"; exit 77
fi
scans="$data/scans"
"$bin/pcl_sq_recognize" "$scans/complex_scene02.gt.pcd" "$data/models/figurine.json" -o "$work/a.json" \
  -render "$work/a.png" > "$work/log.txt" 2>&1 || { cat "$work/log.txt"; exit 1; }
"$bin/pcl_sq_recognize" "$scans/complex_scene02.gt.pcd" "$data/models/figurine.json" -o "$work/b.json" \
  -cloud "$scans/complex_scene02.pcd" -render "$work/b.png" > "$work/log.txt" 2>&1 || { cat "$work/log.txt"; exit 1; }
for f in a b; do
  test -s "$work/$f.json"
  [ "$(head -c 8 "$work/$f.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "$f.png is not a PNG"; exit 1; }
done
if cmp -s "$work/a.png" "$work/b.png"; then echo "the two renders are identical"; exit 1; fi
"$bin/pcl_sq_recognize" "$scans/complex_scene02.gt.pcd" "$data/models/figurine.json" -o "$work/c.json" \
  -cloud "$scans/complex_scene02.pcd" -render "$work/c.png" -render_steps 1 > "$work/log.txt" 2>&1 || { cat "$work/log.txt"; exit 1; }
cmp -s "$work/b.json" "$work/c.json" || { echo "-render_steps changed the detections"; exit 1; }
cmp -s "$work/b.png" "$work/c.png" || { echo "-render_steps changed the verification render"; exit 1; }
for f in c.parts c.selected; do
  [ "$(head -c 8 "$work/$f.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "$f.png is not a PNG"; exit 1; }
done
for pair in "c c.parts" "c c.selected" "c.parts c.selected"; do
  read -r x y <<< "$pair"
  if cmp -s "$work/$x.png" "$work/$y.png"; then echo "$x.png and $y.png are identical"; exit 1; fi
done
# No detection (the H-object is not in the scene): the selected panel shows the scan alone, the other two the parts.
"$bin/pcl_sq_recognize" "$scans/complex_scene02.gt.pcd" "$data/models/h_object.json" -o "$work/d.json" \
  -cloud "$scans/complex_scene02.pcd" -render "$work/d.png" -render_steps 1 > "$work/log.txt" 2>&1 || { cat "$work/log.txt"; exit 1; }
grep -q '"detections": \[\]' "$work/d.json"
test -s "$work/d.parts.png" && test -s "$work/d.selected.png"
if cmp -s "$work/d.parts.png" "$work/d.selected.png"; then echo "the selected panel shows parts without a detection"; exit 1; fi
cmp -s "$work/d.png" "$work/d.selected.png" || { echo "without a detection the verification panel is not the bare scan"; exit 1; }
n=0
for bad in "-render $work/e.png -render_steps 2" "-render_steps 1" "-render $work/e.png -render_steps nan"; do
  n=$((n + 1))
  rc=0
  # shellcheck disable=SC2086 # the options, word-split on purpose
  "$bin/pcl_sq_recognize" "$scans/complex_scene02.gt.pcd" "$data/models/figurine.json" -o "$work/e$n.json" $bad \
    > /dev/null 2>&1 || rc=$?
  [ "$rc" -eq 1 ] || { echo "$bad: exit $rc"; exit 1; }
  test ! -e "$work/e$n.json" && test ! -e "$work/e.png" && test ! -e "$work/e.parts.png"
done
echo "tools_recognize_render: 1 passed, 0 failed"
