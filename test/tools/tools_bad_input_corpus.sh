#!/usr/bin/env bash
# The bad-input corpus (test/tools/bad_input/, described in its README.md) against EVERY pcl_sq_* tool. Each case must
# end within a time bound with exit status 1 and a message on stderr, without a sanitizer report, without creating
# any file in the output directory and without touching the existing output files there (byte compare).
# test/tools/tools_bad_input.sh has the first cases for pcl_sq_fit and pcl_sq_sample; this extends them to all tools.
#   tools_bad_input_corpus.sh <tools dir> <test/tools/bad_input dir> <data dir>
set -u
bin="$1"; corpus="$2"; data="$3"
# Under the sanitizers (scripts/sanitize.sh) the tools are several times slower: a longer bound, same cases.
limit="${PCL_SQ_CASE_TIMEOUT:-$([ -n "${PCL_SQ_SANITIZED:-}" ] && echo 180 || echo 60)}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
out="$work/out"
mkdir -p "$out"
for f in keep.pcd keep.json keep.png; do echo "precious $f" > "$out/$f"; done
(cd "$out" && ls -A | sort && md5sum keep.*) > "$work/out.before"
failures=0; pass=0

# expect_fail <description> <command...>: the checks above.
expect_fail () {
  local what="$1"; shift
  local rc=0
  timeout -k 5 "$limit" "$@" > "$work/stdout" 2> "$work/stderr" < /dev/null || rc=$?
  local why=""
  if [ "$rc" -eq 124 ] || [ "$rc" -eq 137 ]; then why="no answer within $limit s (hang?)"
  elif [ "$rc" -ne 1 ]; then why="exit status $rc (want 1)"
  elif ! grep -q '[[:alnum:]]' "$work/stderr"; then why="no message on stderr"
  elif grep -q -E 'Sanitizer|runtime error:' "$work/stderr"; then why="sanitizer report"
  elif [ -n "${render_case:-}" ] && grep -q -i 'display\|xvfb' "$work/stderr"; then
    why="got as far as the display (the input was accepted)"
  fi
  if [ -z "$why" ] && ! (cd "$out" && ls -A | sort && md5sum keep.*) | cmp -s - "$work/out.before"; then
    why="the output directory changed: $(cd "$out" && ls -A | tr '\n' ' ')"
  fi
  if [ -n "$why" ]; then
    echo "FAIL: $what: $why"; tail -n 5 "$work/stderr" | sed 's/^/    /'
    failures=$((failures + 1))
    rm -rf "$out"; mkdir -p "$out"
    for f in keep.pcd keep.json keep.png; do echo "precious $f" > "$out/$f"; done
    return
  fi
  pass=$((pass + 1))
}

c="$corpus"
# Clouds that no tool may accept as a cloud.
bad_clouds="empty garbage header_only truncated_header truncated_ascii truncated_binary truncated_compressed no_fields
            xyz_unsigned xyz_double xyz_count3 width_height_mismatch width_height_mismatch_binary all_nan
            all_nan_organized coordinates_1e30"
# Superquadric PCD files that no tool may accept as parts (plus every bad cloud above).
bad_sqs="sq_negative_size sq_e_out_of_range sq_zero_e sq_nan sq_size_1e30 sq_centre_1e30 sq_unknown_model_type
         sq_missing_fields"
bad_models="model_cycle model_unknown_part model_negative_size model_e_out_of_range model_unknown_central_part
            model_nan_size model_truncated model_empty model_garbage"
bad_scenes="scene_missing_model scene_negative_size scene_e_out_of_range scene_coordinates_1e30 scene_size_1e30
            scene_huge_sensor scene_zero_sensor scene_negative_noise scene_truncated scene_empty scene_garbage
            scene_kinect_unknown_model scene_kinect_negative_baseline scene_kinect_empty_depth_range
            scene_kinect_options_without_kinect"
for m in $bad_models; do bad_scenes="$bad_scenes scene_$m"; done
ok="$c/ok_organized.pcd"; ok_sq="$c/ok_sq.pcd"; scan="$data/scans/simple_h_object_view1.pcd"

# --- pcl_sq_fit in.pcd out_sq.pcd
t="$bin/pcl_sq_fit"
for f in $bad_clouds; do expect_fail "fit: $f" "$t" "$c/$f.pcd" "$out/new.pcd"; done
for f in $bad_clouds; do expect_fail "fit: $f over an existing output" "$t" "$c/$f.pcd" "$out/keep.pcd"; done
expect_fail "fit: -surface over the input" "$t" "$ok" "$out/new.pcd" -surface "$ok"
expect_fail "fit: -surface = the output" "$t" "$ok" "$out/new.pcd" -surface "$out/new.pcd"
expect_fail "fit: negative -spacing" "$t" "$ok" "$out/new.pcd" -surface "$out/s.pcd" -spacing -1
expect_fail "fit: absurdly small -spacing" "$t" "$ok" "$out/new.pcd" -surface "$out/s.pcd" -spacing 1e-30
expect_fail "fit: negative -label" "$t" "$ok" "$out/new.pcd" -label -3
expect_fail "fit: absent -label" "$t" "$ok" "$out/new.pcd" -label 77
expect_fail "fit: -emin > -emax" "$t" "$ok" "$out/new.pcd" -emin 1.5 -emax 0.5
expect_fail "fit: NaN -emax" "$t" "$ok" "$out/new.pcd" -emax nan
expect_fail "fit: -max_size 0" "$t" "$ok" "$out/new.pcd" -max_size 0
expect_fail "fit: NaN -max_size" "$t" "$ok" "$out/new.pcd" -max_size nan
expect_fail "fit: negative -iterations" "$t" "$ok" "$out/new.pcd" -iterations -5
expect_fail "fit: non-numeric -iterations" "$t" "$ok" "$out/new.pcd" -iterations many
expect_fail "fit: non-numeric -label" "$t" "$ok" "$out/new.pcd" -label one

# --- pcl_sq_sample sq.pcd out.pcd
t="$bin/pcl_sq_sample"
for f in $bad_sqs $bad_clouds; do expect_fail "sample: $f" "$t" "$c/$f.pcd" "$out/keep.pcd"; done
expect_fail "sample: negative -points" "$t" "$ok_sq" "$out/new.pcd" -points -5
expect_fail "sample: huge -points" "$t" "$ok_sq" "$out/new.pcd" -points 1000000000000
expect_fail "sample: negative -outliers" "$t" "$ok_sq" "$out/new.pcd" -outliers -0.1
expect_fail "sample: NaN -noise" "$t" "$ok_sq" "$out/new.pcd" -noise nan
expect_fail "sample: NaN -viewpoint" "$t" "$ok_sq" "$out/new.pcd" -viewpoint nan,0,0
expect_fail "sample: -viewpoint with two numbers" "$t" "$ok_sq" "$out/new.pcd" -viewpoint 1,2
expect_fail "sample: negative -seed" "$t" "$ok_sq" "$out/new.pcd" -seed -1
expect_fail "sample: non-numeric -points" "$t" "$ok_sq" "$out/new.pcd" -points lots
expect_fail "sample: non-numeric -noise" "$t" "$ok_sq" "$out/new.pcd" -noise some

# --- pcl_sq_synth scene.json out.pcd [-gt gt.pcd] [-gt_json gt.json]
t="$bin/pcl_sq_synth"
for s in $bad_scenes; do expect_fail "synth: $s" "$t" "$c/$s.json" "$out/keep.pcd" -gt "$out/g.pcd" -gt_json "$out/keep.json"; done
expect_fail "synth: -threads 0" "$t" "$c/scene_ok.json" "$out/new.pcd" -threads 0
expect_fail "synth: negative -threads" "$t" "$c/scene_ok.json" "$out/new.pcd" -threads -3
expect_fail "synth: huge -threads" "$t" "$c/scene_ok.json" "$out/new.pcd" -threads 100000
expect_fail "synth: -gt = the output" "$t" "$c/scene_ok.json" "$out/new.pcd" -gt "$out/new.pcd"
expect_fail "synth: -gt_json = the scene" "$t" "$c/scene_ok.json" "$out/new.pcd" -gt_json "$c/scene_ok.json"
expect_fail "synth: non-numeric -threads" "$t" "$c/scene_ok.json" "$out/new.pcd" -threads two
expect_fail "synth: unknown option" "$t" "$c/scene_ok.json" "$out/new.pcd" -frobnicate 3

# --- pcl_sq_make_sets out_dir [-models dir]: every bad model as the figurine
t="$bin/pcl_sq_make_sets"
for m in $bad_models; do
  mkdir -p "$work/models_$m" && cp "$c/$m.json" "$work/models_$m/figurine.json"
  expect_fail "make_sets: $m" "$t" "$out/sets" -sets simple -models "$work/models_$m"
done
expect_fail "make_sets: missing models dir" "$t" "$out/sets" -sets simple -models "$work/no_such_dir"
expect_fail "make_sets: unknown set" "$t" "$out/sets" -sets simple,bogus
expect_fail "make_sets: negative -seed" "$t" "$out/sets" -sets simple -seed -1
expect_fail "make_sets: negative -threads" "$t" "$out/sets" -sets simple -threads -1
expect_fail "make_sets: non-numeric -seed" "$t" "$out/sets" -sets simple -seed abc
expect_fail "make_sets: non-numeric -threads" "$t" "$out/sets" -sets simple -threads all
expect_fail "make_sets: bad -realism" "$t" "$out/sets" -sets simple -realism perfect
expect_fail "make_sets: -scenes 0" "$t" "$out/sets" -sensor kinect -sets people -scenes 0
expect_fail "make_sets: non-numeric -scenes" "$t" "$out/sets" -sensor kinect -sets people -scenes few
expect_fail "make_sets: people without -sensor kinect" "$t" "$out/sets" -sets people
for m in $bad_models; do
  mkdir -p "$work/models_human_$m" && cp "$data/models/figurine.json" "$work/models_human_$m/figurine.json" &&
    cp "$c/$m.json" "$work/models_human_$m/human.json"
  expect_fail "make_sets: $m as human.json" "$t" "$out/sets" -sensor kinect -sets people -models "$work/models_human_$m"
done

# --- pcl_sq_segment in.pcd labels.pcd parts.pcd
t="$bin/pcl_sq_segment"
for f in $bad_clouds unorganized; do expect_fail "segment: $f" "$t" "$c/$f.pcd" "$out/keep.pcd" "$out/new.pcd"; done
expect_fail "segment: negative -threshold" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -threshold -1
expect_fail "segment: NaN -threshold" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -threshold nan
expect_fail "segment: zero -seed_window" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -seed_window 0
expect_fail "segment: zero -seed_spacing" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -seed_spacing 0
expect_fail "segment: negative -reseed" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -reseed -1
expect_fail "segment: non-numeric -reseed" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -reseed twice
expect_fail "segment: zero -min_size" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -min_size 0
expect_fail "segment: huge -stages" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -stages 1000000000
expect_fail "segment: negative -threads" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -threads -1
expect_fail "segment: non-numeric -threshold" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -threshold 1cm
expect_fail "segment: non-numeric -seed_window" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -seed_window big
expect_fail "segment: parts.pcd = the input" "$t" "$ok" "$out/new.pcd" "$ok"
expect_fail "segment: negative -smooth" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -smooth -1
expect_fail "segment: huge -smooth" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -smooth 51
expect_fail "segment: non-numeric -smooth" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -smooth yes
expect_fail "segment: zero -smooth_sigma" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -smooth 3 -smooth_sigma 0
expect_fail "segment: NaN -smooth_sigma" "$t" "$scan" "$out/new.pcd" "$out/p.pcd" -smooth 3 -smooth_sigma nan

# --- pcl_sq_evaluate_segmentation gt.pcd labels.pcd [-json out.json]
t="$bin/pcl_sq_evaluate_segmentation"
for f in $bad_clouds label_float; do
  expect_fail "evaluate: gt $f" "$t" "$c/$f.pcd" "$ok" -json "$out/keep.json"
  expect_fail "evaluate: labels $f" "$t" "$ok" "$c/$f.pcd" -json "$out/new.json"
done
expect_fail "evaluate: organized vs unorganized" "$t" "$ok" "$c/unorganized.pcd" -json "$out/new.json"
expect_fail "evaluate: -T 0.2" "$t" "$ok" "$ok" -T 0.2 -json "$out/new.json"
expect_fail "evaluate: -T 2" "$t" "$ok" "$ok" -T 2
expect_fail "evaluate: negative -min_size" "$t" "$ok" "$ok" -min_size -1
expect_fail "evaluate: non-numeric -min_size" "$t" "$ok" "$ok" -min_size few
expect_fail "evaluate: bad -ignore" "$t" "$ok" "$ok" -ignore 1,,2
expect_fail "evaluate: -gt_map div0" "$t" "$ok" "$ok" -gt_map div0
expect_fail "evaluate: -gt_map huge" "$t" "$ok" "$ok" -gt_map div99999999999
expect_fail "evaluate: -json = the ground truth" "$t" "$ok" "$c/unorganized.pcd" -json "$ok"

# --- pcl_sq_recognize scene.pcd model.json -o detections.json [-cloud labels.pcd]
# (an unorganized labelled cloud is fine for -cloud: verification needs labelled points, not an image)
t="$bin/pcl_sq_recognize"; model="$work/figurine.json"; cp "$data/models/figurine.json" "$model"
for f in $bad_clouds $bad_sqs; do expect_fail "recognize: scene $f" "$t" "$c/$f.pcd" "$model" -o "$out/keep.json"; done
for m in $bad_models; do expect_fail "recognize: $m" "$t" "$ok_sq" "$c/$m.json" -o "$out/keep.json"; done
for f in $bad_clouds; do
  expect_fail "recognize: -cloud $f" "$t" "$ok_sq" "$model" -cloud "$c/$f.pcd" -o "$out/new.json"
done
for o in "-max_detections 0" "-max_detections many" "-tolerance -1" "-tolerance nan" "-paper_order 2" "-unseen_free_space -1" "-unseen_free_space nan" "-smooth -1" "-smooth 1.5" "-smooth 99" "-threshold -1" "-threshold nan"; do
  # shellcheck disable=SC2086
  expect_fail "recognize: $o" "$t" "$ok_sq" "$model" -o "$out/new.json" $o
done
expect_fail "recognize: no -o" "$t" "$ok_sq" "$model"
expect_fail "recognize: -o = the model" "$t" "$ok_sq" "$model" -o "$model"

# --- pcl_sq_make_model fit_sq.pcd model.json [-label L] [options]
t="$bin/pcl_sq_make_model"
for f in $bad_clouds $bad_sqs; do expect_fail "make_model: fit $f" "$t" "$c/$f.pcd" "$out/keep.json"; done
expect_fail "make_model: a plain cloud, not a superquadric set" "$t" "$ok" "$out/new.json"
for o in "-margin 0" "-margin -1" "-margin nan" "-shape_margin 0" "-extended_distance -1" "-fit_error_factor 0" \
         "-min_fit_error -1" "-units inch" "-label -3" "-label 99"; do
  # shellcheck disable=SC2086
  expect_fail "make_model: $o" "$t" "$ok_sq" "$out/new.json" $o
done
expect_fail "make_model: no output" "$t" "$ok_sq"
expect_fail "make_model: output = the input" "$t" "$ok_sq" "$ok_sq"

# --- pcl_sq_correspondence_grouping model.pcd scene.pcd -o poses.json [-model_sq fit.pcd]
t="$bin/pcl_sq_correspondence_grouping"
for f in $bad_clouds; do
  expect_fail "correspondence_grouping: model $f" "$t" "$c/$f.pcd" "$ok" -o "$out/keep.json"
  expect_fail "correspondence_grouping: scene $f" "$t" "$ok" "$c/$f.pcd" -o "$out/keep.json"
done
for f in $bad_sqs; do
  expect_fail "correspondence_grouping: -model_sq $f" "$t" "$ok" "$ok" -model_sq "$c/$f.pcd" -o "$out/new.json"
done
for o in "-normal_k 0" "-normal_k many" "-model_ss 0" "-scene_ss -1" "-descr_rad nan" "-max_descr_dist2 0" \
         "-cg_size 0" "-cg_thresh 1" "-threads -1"; do
  # shellcheck disable=SC2086
  expect_fail "correspondence_grouping: $o" "$t" "$ok" "$ok" -o "$out/new.json" $o
done
expect_fail "correspondence_grouping: no -o" "$t" "$ok" "$ok"
expect_fail "correspondence_grouping: one cloud" "$t" "$ok" -o "$out/new.json"
cp "$ok" "$work/scene.pcd"
expect_fail "correspondence_grouping: -o = the scene" "$t" "$ok" "$work/scene.pcd" -o "$work/scene.pcd"

# --- pcl_sq_learn_model model.json scans... -o learned.json (-gt_parts: no segmentation, so every case is quick)
t="$bin/pcl_sq_learn_model"; iso="$data/scans/isolated_walking_view1.pcd"
for f in $bad_clouds label_float; do
  expect_fail "learn_model: scan $f" "$t" "$model" "$c/$f.pcd" -object 0 -gt_parts -o "$out/keep.json"
done
for m in $bad_models; do expect_fail "learn_model: $m" "$t" "$c/$m.json" "$iso" -gt_parts -o "$out/keep.json"; done
# Bad ground-truth superquadrics beside a good scan.
mkdir -p "$work/learn"; cp "$iso" "$work/learn/scan.pcd"
for f in $bad_sqs garbage; do
  cp "$c/$f.pcd" "$work/learn/scan.gt.pcd"
  expect_fail "learn_model: -gt_parts $f" "$t" "$model" "$work/learn/scan.pcd" -object 0 -gt_parts -o "$out/new.json"
done
expect_fail "learn_model: no .gt.json sidecar and no -object" "$t" "$model" "$work/learn/scan.pcd" -gt_parts -o "$out/new.json"
printf 'VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n' > "$work/learn/nolabel.pcd"
cp "$ok_sq" "$work/learn/nolabel.gt.pcd"
expect_fail "learn_model: scan without a label field" "$t" "$model" "$work/learn/nolabel.pcd" -object 0 -gt_parts -o "$out/new.json"
expect_fail "learn_model: no instance of the model" "$t" "$model" "$data/scans/simple_h_object_view1.pcd" -gt_parts -o "$out/new.json"
expect_fail "learn_model: -segmented without the files" "$t" "$model" "$iso" -segmented "$work/nothing" -o "$out/new.json"
for o in "-margin -1" "-margin nan" "-margin wide" "-trim 0.5" "-min_overlap 0" "-min_overlap 1.5" "-p_quantile 2" \
         "-min_P 0" "-min_points 0" "-min_observations 0" "-verification 2" "-connected 2" "-up_axis 2" "-outlier_factor -1" "-tolerance 0" "-max_centre_offset nan" "-object -1" "-threshold -1" "-smooth -1" "-smooth 99" "-smooth two" "-threads -2" \
         "-segmented $work -gt_parts"; do
  # shellcheck disable=SC2086
  expect_fail "learn_model: $o" "$t" "$model" "$iso" -gt_parts -o "$out/new.json" $o
done
expect_fail "learn_model: no -o" "$t" "$model" "$iso" -gt_parts
expect_fail "learn_model: no scan" "$t" "$model" -gt_parts -o "$out/new.json"
expect_fail "learn_model: -o = the model" "$t" "$model" "$iso" -gt_parts -o "$model"
expect_fail "learn_model: -o = a scan" "$t" "$model" "$work/learn/scan.pcd" -object 0 -gt_parts -o "$work/learn/scan.pcd"

# --- pcl_sq_render cloud.pcd [sq.pcd] out.png: bad input is rejected before any display is needed
if [ -x "$bin/pcl_sq_render" ]; then
  t="$bin/pcl_sq_render"; render_case=1
  for f in $bad_clouds; do
    expect_fail "render: cloud $f" env -u DISPLAY PCL_SQ_RENDER_NO_XVFB=1 "$t" "$c/$f.pcd" "$out/keep.png"
  done
  for f in $bad_sqs garbage truncated_binary no_fields; do
    expect_fail "render: parts $f" env -u DISPLAY PCL_SQ_RENDER_NO_XVFB=1 "$t" "$ok" "$c/$f.pcd" "$out/keep.png"
  done
  for o in "-width 0" "-width 1000000000" "-width wide" "-height -1" "-point_size -1" "-opacity 2" "-opacity nan" "-focus x"; do
    # shellcheck disable=SC2086
    expect_fail "render: $o" env -u DISPLAY PCL_SQ_RENDER_NO_XVFB=1 "$t" "$ok" "$ok_sq" "$out/new.png" $o
  done
  unset render_case
fi

echo "tools_bad_input_corpus: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
