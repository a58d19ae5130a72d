#!/usr/bin/env python3
"""Scores pcl_sq_recognize detections against the simulator's ground truth and writes a markdown report
(the analogue of Table 5 of Krivic & Solina 2004). Used by scripts/run_experiments.sh.

usage: recognition_report.py sets_dir results_dir mode [mode ...] > report.md
  results_dir/<mode>/<set>/<scan>.det.json, .trace.txt, .time.txt as written by run_experiments.sh.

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


def main():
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
            index_path = os.path.join(sets_dir, set_name, "index.json")
            if not os.path.exists(index_path):
                continue
            scans = json.load(open(index_path))["scans"]
            total = detected = good = poor = fp = 0
            causes = collections.Counter()
            stages = collections.Counter()
            reals = []
            times = []
            for scan in scans:
                base = os.path.join(results_dir, mode, set_name, scan["name"])
                gt = json.load(open(os.path.join(sets_dir, set_name, scan["name"] + ".gt.json")))
                det = json.load(open(base + ".det.json"))
                trace = open(base + ".trace.txt").read().splitlines() if os.path.exists(base + ".trace.txt") else []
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


if __name__ == "__main__":
    main()
