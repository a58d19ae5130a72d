#!/usr/bin/env python3
"""Ground-truth parts that join into one smooth tube, for pcl_sq_evaluate_segmentation -merge.

Usage: coaxial_part_groups.py SCAN.gt.json [max_angle_deg]   (default 2)

Prints the -merge argument ("3+7,5+8", or "none"): pairs of parts of one object whose main (z) axes are parallel
within max_angle_deg, that lie on one line (the offset between the axes is under 10% of the smaller cross-section
semi-axis), touch or overlap along it, and have the same cross-section (semi-axes a1, a2 within 5%, exponents
within 0.05). Such a pair is one superquadric to any sensor: a straight arm of two equal cylinders is a longer
cylinder. Pairs chain into groups. Standard library only.
"""
import json
import math
import sys

from euler_zyz import rot_zyz


def rotation(euler_deg):
    return rot_zyz(*(math.radians(v) for v in euler_deg))


def coaxial(p, q, max_angle_deg):
    rp, rq = rotation(p["euler_zyz_deg"]), rotation(q["euler_zyz_deg"])
    zp = [rp[i][2] for i in range(3)]
    zq = [rq[i][2] for i in range(3)]
    cosine = abs(sum(a * b for a, b in zip(zp, zq)))
    if cosine < math.cos(math.radians(max_angle_deg)):
        return False
    d = [b - a for a, b in zip(p["t"], q["t"])]
    axial = sum(a * b for a, b in zip(d, zp))
    lateral = math.sqrt(max(0.0, sum(v * v for v in d) - axial * axial))
    cross_p, cross_q = sorted(p["a"][:2]), sorted(q["a"][:2])
    if lateral > 0.1 * min(cross_p[0], cross_q[0]):
        return False
    if abs(axial) > p["a"][2] + q["a"][2]:
        return False
    if any(abs(x - y) > 0.05 * max(x, y) for x, y in zip(cross_p, cross_q)):
        return False
    return all(abs(x - y) <= 0.05 for x, y in zip(p["e"], q["e"]))


def groups(truth, max_angle_deg):
    result = []
    for obj in truth.get("objects", []):
        parts = obj.get("parts", [])
        parent = list(range(len(parts)))

        def find(i):
            while parent[i] != i:
                parent[i] = parent[parent[i]]
                i = parent[i]
            return i

        for i in range(len(parts)):
            for j in range(i + 1, len(parts)):
                if coaxial(parts[i], parts[j], max_angle_deg):
                    parent[find(j)] = find(i)
        members = {}
        for i in range(len(parts)):
            members.setdefault(find(i), []).append(parts[i]["label"])
        result += [sorted(m) for m in members.values() if len(m) > 1]
    return sorted(result)


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    try:
        with open(sys.argv[1]) as f:
            truth = json.load(f)
        max_angle = float(sys.argv[2]) if len(sys.argv) == 3 else 2.0
        found = groups(truth, max_angle)
    except (OSError, ValueError, KeyError, TypeError, IndexError) as error:
        sys.exit("coaxial_part_groups.py: cannot read '%s': %s" % (sys.argv[1], error))
    print(",".join("+".join(str(label) for label in g) for g in found) or "none")


if __name__ == "__main__":
    main()
