#!/usr/bin/env bash
# pcl_sq_recognize -render: a PNG of the scene with the recognised model parts, from a superquadric set alone
# (points sampled on the scene parts) and with the labelled scan; the detections are written either way.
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
echo "tools_recognize_render: 1 passed, 0 failed"
