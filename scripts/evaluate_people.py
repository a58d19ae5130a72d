#!/usr/bin/env python3
"""Scores pcl_sq_recognize detections of the human model on a people set (pcl_sq_make_sets -sensor kinect
-sets people): a detection finds a person when its torso lies within MATCH_DISTANCE of that person's ground-truth
torso centre (X.gt.json) and the person was not found already; every other detection is a false positive, and
one whose matched scene parts are mostly clutter (ground-truth labels >= 100001: free superquadrics = poles,
boxes = furniture) counts as a false positive on clutter; on segmented parts (whose labels say nothing about
the truth), one whose torso lies more than AWAY from the centre of every person part.
Fully visible people: X.people.json (pcl_sq_make_sets' rule, stored in the file).

Usage: evaluate_people.py SET_DIR DET_DIR MODE [-json out.json]
  DET_DIR holds X.det.json per scan X of SET_DIR; MODE is a label for the report (gt or segmented).
Prints one summary line: MODE fully_visible found/total, partly visible found/total, false positives, on clutter.
"""
import glob
import json
import math
import os
import sys

MATCH_DISTANCE = 0.25  # metres: about the torso's half length
AWAY = 0.5  # metres: segmented mode, a false positive whose torso is this far from every person part is on clutter


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 1
    set_dir, det_dir, mode = sys.argv[1:4]
    out_json = sys.argv[sys.argv.index("-json") + 1] if "-json" in sys.argv else None
    scans = sorted(glob.glob(os.path.join(set_dir, "*.people.json")))
    if not scans:
        print("evaluate_people.py: no *.people.json in " + set_dir, file=sys.stderr)
        return 1
    totals = {"fully_visible": 0, "fully_visible_found": 0, "partly_visible": 0, "partly_visible_found": 0,
              "false_positives": 0, "false_positives_on_clutter": 0, "detections": 0}
    per_scan = []
    for people_path in scans:
        name = os.path.basename(people_path)[: -len(".people.json")]
        people = json.load(open(people_path))["people"]
        gt = json.load(open(os.path.join(set_dir, name + ".gt.json")))
        person_parts = [p["t"] for obj in gt["objects"] for p in obj["parts"]]
        torsos = []
        for obj in gt["objects"]:
            torsos.append([p["t"] for p in obj["parts"] if p["name"] == "torso"][0])
        det_path = os.path.join(det_dir, name + ".det.json")
        detections = json.load(open(det_path))["detections"] if os.path.exists(det_path) else []
        found = [False] * len(people)
        fp = fp_clutter = 0
        for d in detections:
            if d["model"] != "human":
                continue
            totals["detections"] += 1
            torso = [p["t"] for p in d["parts"] if p["model_part"] == "torso"][0]
            best, best_dist = -1, MATCH_DISTANCE
            for k, t in enumerate(torsos):
                dist = math.dist(torso, t)
                if not found[k] and dist <= best_dist:
                    best, best_dist = k, dist
            if best >= 0:
                found[best] = True
                continue
            fp += 1
            labels = [m["scene_part"] for m in d["matches"] if m["scene_part"] is not None]
            if mode == "gt":
                fp_clutter += sum(1 for l in labels if l > 100000) * 2 >= len(labels)
            else:  # segmented labels say nothing about the truth: away from every person part = on clutter
                fp_clutter += all(math.dist(torso, q) > AWAY for q in person_parts)
        row = {"scan": name, "people": len(people), "fully_visible": 0, "fully_visible_found": 0,
               "partly_visible_found": 0, "false_positives": fp, "false_positives_on_clutter": fp_clutter}
        for k, p in enumerate(people):
            key = "fully_visible" if p["fully_visible"] else "partly_visible"
            totals[key] += 1
            totals[key + "_found"] += found[k]
            if p["fully_visible"]:
                row["fully_visible"] += 1
                row["fully_visible_found"] += found[k]
            else:
                row["partly_visible_found"] += found[k]
        totals["false_positives"] += fp
        totals["false_positives_on_clutter"] += fp_clutter
        per_scan.append(row)
    if out_json:
        with open(out_json, "w") as f:
            json.dump({"mode": mode, "totals": totals, "scans": per_scan}, f, indent=1)
    t = totals
    print("%s: fully visible found %d/%d (%.1f%%), partly visible found %d/%d, detections %d, false positives %d"
          "%s" % (mode, t["fully_visible_found"], t["fully_visible"],
                  100.0 * t["fully_visible_found"] / max(1, t["fully_visible"]), t["partly_visible_found"],
                  t["partly_visible"], t["detections"], t["false_positives"],
                  ", on clutter %d" % t["false_positives_on_clutter"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
