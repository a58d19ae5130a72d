#!/usr/bin/env python3
"""Compares pcl_sq_recognize's detections with pcl_sq_correspondence_grouping's instances (stdlib only).

usage: compare_pcl_tutorial.py detections.json poses.json times.txt report.md summary.json [overlay_sq.pcd]

The baseline's instance carries the model's fitted superquadric into the scene (-model_sq), so both sides are
superquadrics in scene coordinates: the comparison is the distance between their centres and the angle between
their long axes (the direction of the largest semi-axis), modulo sign (a carton is symmetric end for end).
times.txt: lines "name seconds" (wall-clock of each command).
overlay_sq.pcd (optional): an ASCII superquadric set for pcl_sq_render with our detected part (label 1) and the
baseline's carried model superquadric (label 2).
"""
import json
import math
import sys

from euler_zyz import rot_zyz


def long_axis(part):
    a = part["a"]
    k = max(range(3), key=lambda i: a[i])
    r = rot_zyz(*part["euler_zyz"])
    return [r[0][k], r[1][k], r[2][k]]


def write_overlay(path, parts):
    fields = "x y z a1 a2 a3 e1 e2 phi theta psi label support fit_error model_type".split()
    with open(path, "w") as f:
        f.write("# .PCD v0.7\nVERSION 0.7\nFIELDS %s\n" % " ".join(fields))
        f.write("SIZE %s\n" % " ".join(["4"] * len(fields)))
        f.write("TYPE %s\n" % " ".join(["F"] * 11 + ["U", "U", "F", "U"]))
        f.write("COUNT %s\n" % " ".join(["1"] * len(fields)))
        f.write("WIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n" % (len(parts), len(parts)))
        for part, label in parts:
            values = list(part["t"]) + list(part["a"]) + list(part["e"]) + list(part["euler_zyz"])
            f.write(" ".join("%.9g" % v for v in values) + " %d 0 0 0\n" % label)


def main(argv):
    if len(argv) not in (6, 7):
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1]) as f:
        detections = json.load(f)["detections"]
    with open(argv[2]) as f:
        baseline = json.load(f)
    times = {}
    with open(argv[3]) as f:
        for line in f:
            name, seconds = line.split()
            times[name] = float(seconds)
    ours = detections[0]["parts"][0] if detections else None
    instances = baseline["instances"]
    theirs = instances[0]["parts"][0] if instances and instances[0]["parts"] else None
    summary = {
        "ours_found": ours is not None,
        "baseline_found": bool(instances),
        "ours_detections": len(detections),
        "baseline_instances": len(instances),
        "baseline_correspondences": instances[0]["correspondences"] if instances else 0,
        "times_s": times,
        "baseline_timings_ms": baseline["timings_ms"],
    }
    if ours:
        summary["ours_centre"] = ours["t"]
        summary["ours_score"] = detections[0]["score"]
    if theirs:
        summary["baseline_centre"] = theirs["t"]
    if ours and theirs:
        d = math.dist(ours["t"], theirs["t"])
        u, v = long_axis(ours), long_axis(theirs)
        dot = min(1.0, abs(sum(x * y for x, y in zip(u, v))))
        summary["centre_distance_cm"] = d * 100.0
        summary["long_axis_angle_deg"] = math.degrees(math.acos(dot))
    if detections and theirs:
        # Our detection nearest the baseline's instance, and its rank among ours (1 = the best score).
        nearest = min(range(len(detections)), key=lambda k: math.dist(detections[k]["parts"][0]["t"], theirs["t"]))
        summary["nearest_detection_rank"] = nearest + 1
        summary["nearest_detection_distance_cm"] = 100.0 * math.dist(detections[nearest]["parts"][0]["t"], theirs["t"])
        u, v = long_axis(detections[nearest]["parts"][0]), long_axis(theirs)
        dot = min(1.0, abs(sum(x * y for x, y in zip(u, v))))
        summary["nearest_detection_axis_angle_deg"] = math.degrees(math.acos(dot))
    if len(argv) == 7:
        write_overlay(argv[6], [(p, label) for p, label in ((ours, 1), (theirs, 2)) if p])
    with open(argv[5], "w") as f:
        json.dump(summary, f, indent=2)
        f.write("\n")

    def yes(b):
        return "yes" if b else "no"

    def vec(v):
        return "(" + ", ".join("%.3f" % x for x in v) + ")"

    lines = [
        "# PCL correspondence-grouping tutorial: part-level vs SHOT + geometric consistency",
        "",
        "| | pcl_sq_recognize (one-part superquadric model) | PCL tutorial baseline (SHOT + GC) |",
        "|---|---|---|",
        "| found | %s (%d detection(s)) | %s (%d instance(s), %d correspondences in the best) |"
        % (yes(ours), len(detections), yes(instances), len(instances), summary["baseline_correspondences"]),
        "| carton centre (m, scene) | %s | %s |"
        % (vec(ours["t"]) if ours else "-", vec(theirs["t"]) if theirs else "-"),
        "| wall-clock time (s) | %.2f | %.2f |" % (times.get("recognize", float("nan")), times.get("baseline", float("nan"))),
    ]
    if "centre_distance_cm" in summary:
        lines.append("| centre distance between the two | %.2f cm | |" % summary["centre_distance_cm"])
        lines.append("| angle between the long axes (mod sign) | %.1f deg | |" % summary["long_axis_angle_deg"])
    if "nearest_detection_rank" in summary and summary["nearest_detection_rank"] != 1:
        lines.append("| our detection nearest the baseline's | rank %d of %d: %.2f cm, %.1f deg | |" % (
            summary["nearest_detection_rank"], len(detections), summary["nearest_detection_distance_cm"],
            summary["nearest_detection_axis_angle_deg"]))
    for k, other in enumerate(instances[1:], start=2):
        if other["parts"] and theirs:
            lines.append("")
            lines.append("Baseline instance %d: %d correspondences, %.2f m from the best." % (
                k, other["correspondences"], math.dist(other["parts"][0]["t"], theirs["t"])))
    lines += ["", "Baseline stage times (ms): " + ", ".join(
        "%s %.0f" % (k, v) for k, v in baseline["timings_ms"].items()),
        "pcl_sq_recognize stage times (s): segmentation %.2f, recognition %.2f."
        % (times.get("stage_Segmenting", float("nan")), times.get("stage_Recognizing", float("nan"))),
        "Model making (once, not in the times above): fit %.2f s, pcl_sq_make_model %.2f s."
        % (times.get("fit", float("nan")), times.get("make_model", float("nan")))]
    with open(argv[4], "w") as f:
        f.write("\n".join(lines) + "\n")
    sys.stdout.write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
