#!/usr/bin/env python3
"""Scores pcl_sq_recognize detections against the simulator's ground truth and writes a markdown report
(the analogue of Table 5 of Krivic & Solina 2004). Used by scripts/run_experiments.sh.

usage: recognition_report.py sets_dir results_dir mode [mode ...] > report.md
       recognition_report.py --pick-figures sets_dir results_dir mode > figures.txt
  results_dir/<mode>/<set>/<scan>.det.json, .trace.txt, .time.txt as written by run_experiments.sh. The second form
  chooses the scans to show as the paper's Figs. 9-11 (lines "key mode set scan"); run_experiments.sh renders them
  into results_dir/figures/<key>.png, .parts.png and .selected.png (pcl_sq_recognize -render_steps 1), and the report
  shows those it finds.

A detection counts for a figurine when most of its real matches are parts of that figurine. Its fit is "good"
when every real match names the right part (up to the model's left/right symmetry: swapping every _1/_2 pair is
an equally valid reading) and the refitted torso lies within 5 mm of the true torso; otherwise "poor". A figurine
that is not detected is put down to verification ("rejected at verification": consistent interpretations with at
least P real matches were found and rejected; the stages are counted) or to "too few real matches" (no consistent
interpretation reached P). Any other detection is a false positive.
"""
import collections
import json
import math
import os
import re
import sys


def mirror(name):
    if len(name) > 2 and name[-2] == "_":
        return name[:-1] + ("2" if name[-1] == "1" else "1")
    return name


CENTRAL = {"figurine": "torso", "h_object": "A"}
SET_MODEL = {"isolated": "figurine", "complex": "figurine", "negatives": "figurine", "simple": "h_object"}


def evaluate_geometric(gt, det, model):
    """Segmented scans: scene labels are the segmentation's, so detections are matched by geometry. A detection
    counts for the object whose central part lies within 15 mm of its refitted central part; its fit is good
    when every real match's refitted part lies within 10 mm of the true part of that name (or of its mirror)."""
    central = CENTRAL[model]
    objects = []
    for o, obj in enumerate(gt["objects"]):
        if obj.get("model_name") == model:
            objects.append({"index": o, "parts": {p["name"]: p["t"] for p in obj["parts"]}})
    results, claimed, false_positives = [], set(), 0
    for d in det["detections"]:
        if d["model"] != model:
            continue
        centres = {p["model_part"]: p["t"] for p in d["parts"]}
        best = min(objects, key=lambda f: math.dist(f["parts"][central], centres[central]), default=None)
        if best is None or best["index"] in claimed or math.dist(best["parts"][central], centres[central]) > 15:
            false_positives += 1
            continue
        claimed.add(best["index"])
        real = [m["model_part"] for m in d["matches"] if m["scene_part"] is not None]
        good = all(min(math.dist(centres[n], best["parts"][n]), math.dist(centres[n], best["parts"][mirror(n)]))
                   < 10 for n in real)
        results.append({"figurine": best["index"], "real": len(real), "good": good})
    return objects, results, claimed, false_positives


def evaluate_scan(gt, det, trace_lines, model="figurine", geometric=False):
    if geometric:
        objects, results, claimed, false_positives = evaluate_geometric(gt, det, model)
        rejected = sum(1 for line in trace_lines if len(line.split()) >= 3 and line.split()[2] == "rejected")
        misses = ["verification" if rejected else "too_few" for f in objects if f["index"] not in claimed]
        return objects, results, misses, false_positives, collections.Counter()
    central = CENTRAL[model]
    figurines = []
    for o, obj in enumerate(gt["objects"]):
        if obj.get("model_name") != model:
            continue
        figurines.append({"index": o, "labels": {p["label"]: p["name"] for p in obj["parts"]},
                          "torso": next(p["t"] for p in obj["parts"] if p["name"] == central)})
    results = []
    claimed = set()
    false_positives = 0
    for d in det["detections"]:
        if d["model"] != model:
            continue
        real = [m for m in d["matches"] if m["scene_part"] is not None]
        best = None
        for f in figurines:
            hits = sum(1 for m in real if m["scene_part"] in f["labels"])
            if hits * 2 > len(real) and (best is None or hits > best[1]):
                best = (f, hits)
        if best is None or best[0]["index"] in claimed:
            false_positives += 1
            continue
        f = best[0]
        claimed.add(f["index"])
        direct = sum(1 for m in real if f["labels"].get(m["scene_part"]) == m["model_part"])
        mirrored = sum(1 for m in real if f["labels"].get(m["scene_part"]) == mirror(m["model_part"]))
        correct = max(direct, mirrored)
        torso = next(p["t"] for p in d["parts"] if p["model_part"] == central)
        torso_error = math.dist(torso, f["torso"])
        good = correct == len(real) and torso_error < 5.0
        results.append({"figurine": f["index"], "real": len(real), "correct": correct, "good": good,
                        "torso_error": torso_error})
    rejected_stages = collections.Counter()
    for line in trace_lines:
        parts = line.split()
        if len(parts) >= 3 and parts[2] == "rejected":
            rejected_stages[parts[3].strip("[]") if len(parts) > 3 else "?"] += 1
    misses = []
    for f in figurines:
        if f["index"] in claimed:
            continue
        misses.append("verification" if sum(rejected_stages.values()) > 0 else "too_few")
    return figurines, results, misses, false_positives, rejected_stages


def load_scan(sets_dir, results_dir, mode, set_name, name):
    """The ground truth, detections and trace lines of one scan of one mode."""
    base = os.path.join(results_dir, mode, set_name, name)
    gt = json.load(open(os.path.join(sets_dir, set_name, name + ".gt.json")))
    det = json.load(open(base + ".det.json"))
    trace = open(base + ".trace.txt").read().splitlines() if os.path.exists(base + ".trace.txt") else []
    return gt, det, trace


def scan_names(sets_dir, set_name):
    index_path = os.path.join(sets_dir, set_name, "index.json")
    if not os.path.exists(index_path):
        return []
    return [scan["name"] for scan in json.load(open(index_path))["scans"]]


def outcome(sets_dir, results_dir, mode, set_name, name):
    """(objects, results, misses, false positives) of one scan, scored as in the tables."""
    gt, det, trace = load_scan(sets_dir, results_dir, mode, set_name, name)
    objects, results, misses, false_positives, _ = evaluate_scan(
        gt, det, trace, SET_MODEL[set_name], geometric=mode.startswith("segmented"))
    return objects, results, misses, false_positives


def parse_log(path):
    """(scene parts, recognition ms) from a pcl_sq_recognize log: the parts loaded ("N scene parts") or segmented
    ("Segmenting ... N parts"), and the "Recognizing" stage's time; None where the log does not say."""
    parts = milliseconds = None
    if os.path.exists(path):
        for line in open(path).read().splitlines():
            m = re.search(r"\[done, ([0-9.]+) ms : ([0-9]+) (?:scene )?parts", line)
            if m and ("scene parts" in line or line.startswith("> Segmenting")):
                parts = int(m.group(2))
            m = re.match(r"> Recognizing \[done, ([0-9.]+) ms", line)
            if m:
                milliseconds = float(m.group(1))
    return parts, milliseconds


def model_parts(model_name):
    """The number of parts of a bundled model (data/models/<name>.json beside this script's directory)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "models", model_name + ".json")
    return len(json.load(open(path))["parts"]) if os.path.exists(path) else None


def median_max(values, fmt):
    if not values:
        return "-"
    values = sorted(values)
    return (fmt + " / " + fmt) % (values[len(values) // 2], values[-1])


def print_table1(sets_dir, results_dir, modes):
    """Table 1's analogue (the paper's processing times): per mode and set, model parts, scene parts, objects,
    objects found and the recognition time (the tool's "Recognizing" stage: search and verification, without
    loading or segmentation), next to the paper's inputs."""
    print("## Processing times (Table 1's analogue)\n")
    print("Per scan: the scene parts searched and the time of `pcl_sq_recognize`'s \"Recognizing\" stage (search and "
          "verification; not loading, segmentation or rendering), median / max over the set's scans, one process at "
          "a time on this machine. Objects: the model's objects in the set; found: detections that are one of them. "
          "The paper (C++, 2004): H-object 1 (Figs. 5, 6): 3 model parts, 6 scene parts, 1 object, 2.9 s; H-object 2 "
          "(Fig. 9): 3, 8, 1, 3.4 s; toy figurine 1 (Fig. 11): 10, 183, 2, 48.7 s; toy figurine 2: 10, 121, 2, 42.5 s.\n")
    print("| mode | set | scans | model parts | scene parts | objects | found | recognition time (ms) |")
    print("|---|---|---|---|---|---|---|---|")
    for mode in modes:
        for set_name in ("simple", "isolated", "complex", "negatives"):
            names = scan_names(sets_dir, set_name)
            if not names:
                continue
            parts, times, objects, found = [], [], 0, 0
            for name in names:
                n, ms = parse_log(os.path.join(results_dir, mode, set_name, name + ".log.txt"))
                if n is not None:
                    parts.append(n)
                if ms is not None:
                    times.append(ms)
                o, results, _, _ = outcome(sets_dir, results_dir, mode, set_name, name)
                objects += len(o)
                found += len(results)
            print("| %s | %s | %d | %s | %s | %d | %d | %s |" % (
                mode, set_name, len(names), model_parts(SET_MODEL[set_name]) or "-", median_max(parts, "%d"),
                objects, found, median_max(times, "%.0f")))
    print()


# The figures, in the report's order: key, the paper's figure it stands for, and what it shows.
FIGURES = [
    ("simple", "Fig. 9", "a simple scene, the H-object recognised"),
    ("isolated", "Fig. 10", "a single figurine, recognised with a good fit"),
    ("complex", "Fig. 11", "a complex scene, every figurine recognised with a good fit"),
    ("miss", None, "a figurine missed"),
    ("false_positive", None, "a false positive"),
]


def pick_figures(sets_dir, results_dir, mode):
    """The first scan (in each set's index order) that shows each figure's case; a case no scan shows is left
    out. The complex figure falls back to the complex scene with the most figurines found."""
    picks = {}
    best_complex = None
    for set_name in ("simple", "isolated", "complex", "negatives"):
        for name in scan_names(sets_dir, set_name):
            if not os.path.exists(os.path.join(results_dir, mode, set_name, name + ".det.json")):
                continue
            objects, results, misses, false_positives = outcome(sets_dir, results_dir, mode, set_name, name)
            all_good = objects and not misses and not false_positives and all(r["good"] for r in results)
            if set_name in ("simple", "isolated") and all_good:
                picks.setdefault(set_name, (set_name, name))
            if set_name == "complex":
                if all_good and len(objects) >= 2:
                    picks.setdefault("complex", (set_name, name))
                found = sum(1 for r in results if r["good"]) - false_positives
                if best_complex is None or found > best_complex[0]:
                    best_complex = (found, name)
            if misses and set_name in ("isolated", "complex"):
                picks.setdefault("miss", (set_name, name))
            if false_positives:
                picks.setdefault("false_positive", (set_name, name))
    if "complex" not in picks and best_complex is not None:
        picks["complex"] = ("complex", best_complex[1])
    return [(key, picks[key][0], picks[key][1]) for key, _, _ in FIGURES if key in picks]


def print_figures(sets_dir, results_dir):
    """The figures run_experiments.sh rendered (results_dir/figures/figures.txt and the PNGs beside it)."""
    listing = os.path.join(results_dir, "figures", "figures.txt")
    if not os.path.exists(listing):
        return
    rows = [line.split() for line in open(listing).read().splitlines() if len(line.split()) == 4]
    shown = [r for r in rows if all(os.path.exists(os.path.join(results_dir, "figures", r[0] + suffix))
                                    for suffix in (".png", ".parts.png", ".selected.png"))]
    print("## Figures\n")
    if not shown:
        print("No figure was rendered (pcl_sq_render needs an X display or xvfb-run; see `%s`).\n" %
              os.path.join("figures", "render.log"))
        return
    print("As the paper's Figs. 9-11, each scan in three panels, framed alike (`pcl_sq_recognize -render F.png "
          "-render_steps 1`): the scan with the scene parts, the scene parts the detections matched, and the "
          "verification, the model's parts refitted to the range data (panels B, C and D of Figs. 9 and 11, A, B and C "
          "of Fig. 10). Points and parts are coloured by "
          "scene label; a wildcard's refitted part gets a colour of its own.\n")
    what = {key: (paper, text) for key, paper, text in FIGURES}
    for key, mode, set_name, name in shown:
        objects, results, misses, false_positives = outcome(sets_dir, results_dir, mode, set_name, name)
        paper, text = what.get(key, (None, key))
        found = ", ".join("%d real matches, %s fit" % (r["real"], "good" if r["good"] else "poor") for r in results)
        summary = "%d of %d %s objects found%s" % (len(results), len(objects), SET_MODEL[set_name],
                                                     " (" + found + ")" if found else "")
        if misses:
            summary += "; missed: " + ", ".join(
                "rejected at verification" if m == "verification" else "too few real matches" for m in misses)
        summary += "; %d false positive%s" % (false_positives, "" if false_positives == 1 else "s")
        print("**%s%s** — mode `%s`, %s/%s: %s.\n" % (
            text[0].upper() + text[1:], " (the paper's %s)" % paper if paper else "", mode, set_name, name, summary))
        print("| scene parts | selected for the hypotheses | verification |\n|---|---|---|")
        print("| %s |\n" % " | ".join("![%s](figures/%s%s)" % (label, key, suffix) for label, suffix in (
            ("scene parts", ".parts.png"), ("selected", ".selected.png"), ("verification", ".png"))))


def main():
    if len(sys.argv) == 5 and sys.argv[1] == "--pick-figures":
        for key, set_name, name in pick_figures(sys.argv[2], sys.argv[3], sys.argv[4]):
            print(key, sys.argv[4], set_name, name)
        return
    sets_dir, results_dir, modes = sys.argv[1], sys.argv[2], sys.argv[3:]
    print("# Recognition experiments (benchmark sets)\n")
    print("Generated by `scripts/run_experiments.sh`. Scenes: `out/benchmark_sets` (`pcl_sq_make_sets`, default "
          "seeds: realistic parts, 0.2 mm noise, projector shadows; the `simple` set has ideal parts and is searched "
          "with `data/models/h_object.json`, central part A in place of the torso below). Model `data/models/figurine.json` with the "
          "paper's constraints (Table 3) and verification parameters (Table 4), unchanged. Scene parts: the "
          "simulator's ground-truth superquadrics (`*.gt.pcd`), i.e. a perfect segmentation of the realistic "
          "(deformed) parts.\n")
    print("Modes: " + ", ".join("`%s`" % m for m in modes) + " — `gt_surface`: verification refits to points on "
          "the scene superquadrics' surfaces; `gt_scan`: verification refits to the labelled range points of the "
          "scan (`-cloud scan.pcd`); `segmented`: the raw scan is segmented first (recover-and-select, "
          "`SuperquadricSegmentation` defaults) and its parts and labels are used; detections are then scored by "
          "geometry (central part within 15 mm of the truth; good fit: every matched part within 10 mm of its "
          "true part); `segmented_learned`: the raw scan segmented by `pcl_sq_segment` with the pipeline's options "
          "(below), then `X.parts.pcd -cloud X.labels.pcd` searched with the figurine model learned (`pcl_sq_learn_model -segmented`) from a separate learning set "
          "of segmented scans (`pcl_sq_make_sets -sets isolated -seed 7`: other orientations and part deformations, "
          "the same seven postures), `figurine_learned.json` beside this report; the simple set keeps "
          "`h_object.json`.\n")
    pipeline = os.path.join(results_dir, "segmented_learned", "pipeline.txt")
    if "segmented_learned" in modes and os.path.exists(pipeline):
        print("`segmented_learned` pipeline (`run_experiments.sh` PIPELINE): `%s`.\n" % open(pipeline).read().strip())
    print("Good fit: every real match names the right part (up to the left/right symmetry) and the refitted torso "
          "is within 5 mm of the truth. Not detected: *verification* = consistent interpretations with >= P real "
          "matches were all rejected; *too few* = none reached the model's P (5 for Table 3; the learned model's in `figurine_learned.json`).\n")
    for mode in modes:
        print("## Mode `%s`\n" % mode)
        for set_name in ("isolated", "complex", "negatives", "simple"):
            scans = scan_names(sets_dir, set_name)
            if not scans:
                continue
            total = detected = good = poor = fp = 0
            causes = collections.Counter()
            stages = collections.Counter()
            reals = []
            times = []
            for name in scans:
                base = os.path.join(results_dir, mode, set_name, name)
                gt, det, trace = load_scan(sets_dir, results_dir, mode, set_name, name)
                if os.path.exists(base + ".time.txt"):
                    times.append(float(open(base + ".time.txt").read().split()[0]))
                figurines, results, misses, false_positives, rejected = evaluate_scan(
                    gt, det, trace, SET_MODEL[set_name], geometric=mode.startswith("segmented"))
                total += len(figurines)
                detected += len(results)
                good += sum(1 for r in results if r["good"])
                poor += sum(1 for r in results if not r["good"])
                reals += [r["real"] for r in results]
                causes.update(misses)
                fp += false_positives
                if misses:
                    stages.update(rejected)
            print("### %s: %d scans, %d %s objects\n" % (set_name, len(scans), total, SET_MODEL[set_name]))
            if total:
                print("| detected | good fit | poor fit | not detected | cause: verification | cause: too few real "
                      "matches | mean real matches | false positives |")
                print("|---|---|---|---|---|---|---|---|")
                print("| %d | %d | %d | %d | %d | %d | %s | %d |\n" % (
                    detected, good, poor, total - detected, causes["verification"], causes["too_few"],
                    "%.1f" % (sum(reals) / len(reals)) if reals else "-", fp))
                if stages:
                    print("Rejections in the scans where the figurine was missed, by verification stage: " +
                          ", ".join("%s %d" % kv for kv in sorted(stages.items())) + ".\n")
            else:
                print("| scans | false positives |\n|---|---|\n| %d | %d |\n" % (len(scans), fp))
            if times:
                times.sort()
                print("Recognition time per scan (tool wall time incl. loading): median %.0f ms, max %.0f ms.\n" % (
                    times[len(times) // 2], times[-1]))
    print_table1(sets_dir, results_dir, modes)
    print_figures(sets_dir, results_dir)


if __name__ == "__main__":
    main()
