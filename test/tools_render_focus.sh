#!/usr/bin/env bash
# pcl_sq_render -focus: 'parts' frames the parts (a different, closer view than 'all'); bad values exit 1.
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
test ! -e "$work/x.png" && test ! -e "$work/y.png"
echo "tools_render_focus: 1 passed, 0 failed"
