#!/usr/bin/env bash
# pcl_sq_render -focus: 'parts' frames the parts (a different, closer view than 'all'); bad values exit 1.
# -frame F.pcd frames F.pcd's parts instead: the same image as -focus parts when F is the drawn parts file, the same
# framing without drawing them; with -focus parts, a file that is not a superquadric PCD, none or a missing one: exit 1.
set -eu
bin="$1"; scans="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
scan="$scans/isolated_walking_view1.pcd"; gt="$scans/isolated_walking_view1.gt.pcd"
"$bin/pcl_sq_render" "$scan" "$gt" "$work/all.png" -width 200 -height 200 > /dev/null 2>&1
"$bin/pcl_sq_render" "$scan" "$gt" "$work/parts.png" -width 200 -height 200 -focus parts > /dev/null 2>&1
test -s "$work/all.png" && test -s "$work/parts.png"
if cmp -s "$work/all.png" "$work/parts.png"; then echo "-focus parts rendered the same image"; exit 1; fi
# The framed view shows the parts larger: its PNG (less flat background) is bigger.
[ "$(stat -c %s "$work/parts.png")" -gt "$(stat -c %s "$work/all.png")" ] || { echo "focus did not zoom in"; exit 1; }
rc=0; "$bin/pcl_sq_render" "$scan" "$gt" "$work/x.png" -focus nonsense > /dev/null 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { echo "bad -focus: exit $rc"; exit 1; }
rc=0; "$bin/pcl_sq_render" "$scan" "$work/y.png" -focus parts > /dev/null 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { echo "-focus parts without parts: exit $rc"; exit 1; }
"$bin/pcl_sq_render" "$scan" "$gt" "$work/frame.png" -width 200 -height 200 -frame "$gt" > /dev/null 2>&1
cmp -s "$work/parts.png" "$work/frame.png" || { echo "-frame of the drawn parts differs from -focus parts"; exit 1; }
"$bin/pcl_sq_render" "$scan" "$work/cloud.png" -width 200 -height 200 > /dev/null 2>&1
"$bin/pcl_sq_render" "$scan" "$work/cloud_framed.png" -width 200 -height 200 -frame "$gt" > /dev/null 2>&1
test -s "$work/cloud.png" && test -s "$work/cloud_framed.png"
if cmp -s "$work/cloud.png" "$work/cloud_framed.png"; then echo "-frame did not change the cloud's view"; exit 1; fi
if cmp -s "$work/cloud_framed.png" "$work/frame.png"; then echo "-frame drew the framed parts"; exit 1; fi
n=0
for bad in "-frame $gt -focus parts" "-frame $scan" "-frame" "-frame $work/missing.pcd"; do
  n=$((n + 1))
  rc=0
  # shellcheck disable=SC2086 # the options, word-split on purpose
  "$bin/pcl_sq_render" "$scan" "$gt" "$work/bad$n.png" $bad > /dev/null 2>&1 || rc=$?
  [ "$rc" -eq 1 ] || { echo "$bad: exit $rc"; exit 1; }
  test ! -e "$work/bad$n.png"
done
test ! -e "$work/x.png" && test ! -e "$work/y.png"
echo "tools_render_focus: 1 passed, 0 failed"
