#!/usr/bin/env bash
# Tools with several outputs write them all or none: pcl_sq_synth (out.pcd, -gt, -gt_json) and pcl_sq_segment
# (labels.pcd, parts.pcd, -label_image). A failure on a later output (a destination that is a directory, a folder
# that does not exist) exits 1, leaves every earlier output as it was and leaves no temporary file behind.
set -eu
bin="$1"; corpus="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
scene="$corpus/scene_ok.json"

# Expect exit status 1 (not a crash, not a sanitizer report); the command's output goes to $work/last.log.
fails () {
  local status=0
  "$@" > last.log 2>&1 || status=$?
  [ "$status" = 1 ] || { echo "expected status 1, got $status: $*"; cat last.log; exit 1; }
}
# The file holds exactly the given line (what the test put there).
holds () { printf '%s\n' "$2" | cmp -s - "$1"; }
# The folder holds exactly the given names (no temporaries, nothing else created).
only () {
  local dir="$1"; shift
  [ "$(ls -A "$dir" | sort | tr '\n' ' ')" = "$(printf '%s\n' "$@" | sort | tr '\n' ' ')" ] ||
    { echo "in $dir: expected '$*', found: $(ls -A "$dir" | tr '\n' ' ')"; exit 1; }
}

# --- pcl_sq_synth
mkdir ok && "$bin/pcl_sq_synth" "$scene" ok/out.pcd -gt ok/gt.pcd -gt_json ok/gt.json > /dev/null 2>&1
only ok out.pcd gt.pcd gt.json
# -gt is a directory: out.pcd keeps its previous content.
mkdir s1 s1/gt.pcd && echo previous > s1/out.pcd
fails "$bin/pcl_sq_synth" "$scene" s1/out.pcd -gt s1/gt.pcd -gt_json s1/gt.json
grep -q directory last.log
holds s1/out.pcd previous || { echo "synth: out.pcd was replaced although -gt failed"; exit 1; }
only s1 out.pcd gt.pcd
# -gt_json in a folder that does not exist: out.pcd and -gt keep their previous content.
mkdir s2 && echo previous > s2/out.pcd && echo previous gt > s2/gt.pcd
fails "$bin/pcl_sq_synth" "$scene" s2/out.pcd -gt s2/gt.pcd -gt_json s2/missing/gt.json
holds s2/out.pcd previous && holds s2/gt.pcd "previous gt" ||
  { echo "synth: earlier outputs replaced although -gt_json failed"; exit 1; }
only s2 out.pcd gt.pcd

# --- pcl_sq_segment, on the synthetic scan (noise-free: the threshold cannot be estimated, it is given)
mkdir g0 && "$bin/pcl_sq_segment" -threshold 0.5 ok/out.pcd g0/labels.pcd g0/parts.pcd -label_image g0/labels.png > /dev/null 2>&1
only g0 labels.pcd parts.pcd labels.png
# parts.pcd is a directory: labels.pcd keeps its previous content.
mkdir g1 g1/parts.pcd && echo previous > g1/labels.pcd
fails "$bin/pcl_sq_segment" -threshold 0.5 ok/out.pcd g1/labels.pcd g1/parts.pcd
grep -q directory last.log
holds g1/labels.pcd previous || { echo "segment: labels.pcd was replaced although parts.pcd failed"; exit 1; }
only g1 labels.pcd parts.pcd
# -label_image in a folder that does not exist: labels.pcd and parts.pcd keep their previous content.
mkdir g2 && echo previous > g2/labels.pcd && echo previous parts > g2/parts.pcd
fails "$bin/pcl_sq_segment" -threshold 0.5 ok/out.pcd g2/labels.pcd g2/parts.pcd -label_image g2/missing/labels.png
holds g2/labels.pcd previous && holds g2/parts.pcd "previous parts" ||
  { echo "segment: earlier outputs replaced although -label_image failed"; exit 1; }
only g2 labels.pcd parts.pcd
echo "all-or-nothing outputs: ok"
