#!/usr/bin/env bash
# pcl_sq_evaluate_segmentation: a labelled scan against itself is all correct with the summary line last; a
# hand-made under-segmentation is found; JSON output; bad input (missing file, no label field, size mismatch,
# garbage, T outside (0.5, 1]) exits 1 with an error message.
set -u
bin="$1"; data="$2"
tool="$bin/pcl_sq_evaluate_segmentation"
scan="$data/scans/complex_scene02.pcd"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
pass=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL: $*"; failures=$((failures+1)); }

# Help lists the defaults.
if "$tool" -h | grep -q "default: 0.8"; then ok; else bad "-h shows no defaults"; fi

# Self-evaluation: all correct, nothing else, summary last.
out=$(timeout 60 "$tool" "$scan" "$scan" -json "$work/self.json"); rc=$?
last=$(echo "$out" | tail -1)
echo "$last"
if [ "$rc" -eq 0 ] && echo "$last" | grep -Eq '^hoover T=0\.80: gt ([0-9]+), machine \1, correct \1, over 0, under 0, missed 0, noise 0$'
then ok; else bad "self-evaluation: exit $rc, last line '$last'"; fi
if grep -q '"under": 0' "$work/self.json" && grep -q '"summary": "hoover T=0.80' "$work/self.json"; then ok
else bad "self-evaluation JSON"; fi
if command -v python3 > /dev/null; then
  if python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['correct']==d['gt_regions']>0" "$work/self.json"
  then ok; else bad "JSON does not parse or is wrong"; fi
fi
out=$("$tool" "$scan" "$scan" -T 0.95 -min_size 500 -ignore 0,1 | tail -1)
if echo "$out" | grep -Eq '^hoover T=0\.95: gt ([0-9]+), machine \1, correct \1, over 0, under 0, missed 0, noise 0$'
then ok; else bad "options: '$out'"; fi
# Mapping the ground truth to objects (label / 100000: three groups) while the machine keeps the parts: each
# group is over-segmented.
out=$("$tool" "$scan" "$scan" -gt_map div100000 | tail -1)
if echo "$out" | grep -Eq '^hoover T=0\.80: gt 3, machine [0-9]+, correct 0, over 3, under 0, missed 0, noise 0$'
then ok; else bad "-gt_map: '$out'"; fi

# Hand-made organized 3x2 clouds: GT regions 1 and 2 merged into machine region 5, region 3 correct.
pcd() { # file, labels...
  local f="$1"; shift
  { printf 'VERSION .7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA ascii\n'
    local i=0; for l in "$@"; do echo "$i 0 1 $l"; i=$((i+1)); done; } > "$f"
}
pcd "$work/gt.pcd" 1 1 2 2 3 3
pcd "$work/seg.pcd" 5 5 5 5 7 7
out=$("$tool" "$work/gt.pcd" "$work/seg.pcd" -min_size 1 | tail -1)
if [ "$out" = "hoover T=0.80: gt 3, machine 2, correct 1, over 0, under 1, missed 0, noise 0" ]; then ok
else bad "under-segmentation: '$out'"; fi

# -merge: ground-truth regions 1 and 2 counted as one region, which machine region 5 then detects correctly;
# chained with -gt_map (merge first, on raw labels).
out=$("$tool" "$work/gt.pcd" "$work/seg.pcd" -min_size 1 -merge 1+2 | tail -1)
if [ "$out" = "hoover T=0.80: gt 2, machine 2, correct 2, over 0, under 0, missed 0, noise 0" ]; then ok
else bad "-merge: '$out'"; fi
out=$("$tool" "$work/gt.pcd" "$work/seg.pcd" -min_size 1 -merge 2+3 | tail -1)
if [ "$out" = "hoover T=0.80: gt 2, machine 2, correct 0, over 0, under 0, missed 2, noise 2" ]; then ok
else bad "-merge 2+3: '$out'"; fi
pcd "$work/gt10.pcd" 10 10 20 20 31 31
out=$("$tool" "$work/gt10.pcd" "$work/seg.pcd" -min_size 1 -merge 10+20 -gt_map div10 | tail -1)
if [ "$out" = "hoover T=0.80: gt 2, machine 2, correct 2, over 0, under 0, missed 0, noise 0" ]; then ok
else bad "-merge with -gt_map: '$out'"; fi
out=$("$tool" "$work/gt.pcd" "$work/seg.pcd" -min_size 1 -merge 1+2 -json "$work/merge.json" | tail -1)
if grep -q '"merge": "1+2"' "$work/merge.json"; then ok; else bad "-merge not in the JSON"; fi

# Part shapes: the bundled scan's ground-truth superquadrics against themselves are the truth (every ratio 1;
# a part recovered too large is test_segmentation_evaluation's PartShapeEvaluation).
gt_parts="$data/scans/complex_scene02.gt.pcd"
out=$("$tool" "$scan" "$scan" -parts "$gt_parts" -gt_parts "$gt_parts" -json "$work/shapes.json")
if echo "$out" | grep -Eq "part shapes: [1-9][0-9]* correct superquadric detections; volume / true volume median 1.00 \(10%: 1.00, 90%: 1.00\)"
then ok; else bad "-parts self: $(echo "$out" | grep 'part shapes')"; fi
if echo "$out" | grep -Eq "^ +[0-9]+ +[0-9]+ +correct +[0-9]+ +1.00  1.00 1.00 1.00$"; then ok; else bad "-parts: no shape column"; fi
if [ "$(echo "$out" | tail -1 | cut -c1-7)" = "hoover " ]; then ok; else bad "-parts: summary not last"; fi
if command -v python3 > /dev/null; then
  if python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert len(d['part_shapes'])>0 and all(abs(r['volume_ratio']-1)<1e-6 for r in d['part_shapes'])" "$work/shapes.json"
  then ok; else bad "-parts JSON"; fi
fi

# Bad input: exit status 1 and an error message each.
printf 'VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA ascii\n1 0 1\n2 0 1\n3 0 1\n4 0 1\n5 0 1\n6 0 1\n' > "$work/nolabel.pcd"
printf 'garbage\x00\x01\x02 not a pcd\n' > "$work/garbage.pcd"
expect_fail() { # description, arguments...
  local what="$1"; shift
  local out rc
  out=$(timeout 60 "$tool" "$@" 2>&1); rc=$?
  if [ "$rc" -ne 1 ]; then bad "$what: exit status $rc (want 1)"; echo "$out" | tail -3; return; fi
  if ! echo "$out" | grep -qi "error\|usage"; then bad "$what: no error message"; return; fi
  ok
}
expect_fail "no arguments"
expect_fail "one file" "$scan"
expect_fail "missing file" "$scan" "$work/does_not_exist.pcd"
expect_fail "missing ground truth" "$work/does_not_exist.pcd" "$scan"
expect_fail "no label field" "$work/gt.pcd" "$work/nolabel.pcd"
expect_fail "size mismatch" "$scan" "$data/clouds/superellipsoid_truth.pcd"
expect_fail "size mismatch (reversed)" "$data/clouds/superellipsoid_truth.pcd" "$work/gt.pcd"
expect_fail "garbage file" "$scan" "$work/garbage.pcd"
expect_fail "T=0.3" "$scan" "$scan" -T 0.3
expect_fail "T=0.5" "$scan" "$scan" -T 0.5
expect_fail "T=1.5" "$scan" "$scan" -T 1.5
expect_fail "bad -ignore" "$scan" "$scan" -ignore 0,x
expect_fail "bad -gt_map" "$scan" "$scan" -gt_map mul3
for m in 1 1+ +1 1+1 1+2,2+3 1+2, x+2 1+4294967296; do expect_fail "bad -merge '$m'" "$scan" "$scan" -merge "$m"; done
expect_fail "negative -min_size" "$scan" "$scan" -min_size -4
expect_fail "-json over an input" "$work/gt.pcd" "$work/seg.pcd" -json "$work/seg.pcd"
expect_fail "-parts without -gt_parts" "$scan" "$scan" -parts "$gt_parts"
expect_fail "-gt_parts without -parts" "$scan" "$scan" -gt_parts "$gt_parts"
expect_fail "-parts with -merge" "$scan" "$scan" -parts "$gt_parts" -gt_parts "$gt_parts" -merge 1+2
expect_fail "-parts with -gt_map" "$scan" "$scan" -parts "$gt_parts" -gt_parts "$gt_parts" -gt_map div10
expect_fail "-parts not a superquadric PCD" "$scan" "$scan" -parts "$scan" -gt_parts "$gt_parts"
expect_fail "-parts missing" "$scan" "$scan" -parts "$work/none.pcd" -gt_parts "$gt_parts"
if [ "$(head -c 11 "$work/seg.pcd")" = "VERSION .7" ]; then ok; else bad "-json clobbered an input"; fi

echo "tools_evaluate_segmentation: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
