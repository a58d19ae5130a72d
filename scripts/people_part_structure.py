#!/usr/bin/env python3
"""How a segmentation cuts up the fully visible people of a people set: per upper/lower limb pair (upper arm and
forearm, thigh and shank) whether the two come out as separate parts, as one part (merged), or split between
several (fragmented), and what share of each torso's points its largest piece holds.

usage: people_part_structure.py PEOPLE_SET_DIR SEG_DIR
  PEOPLE_SET_DIR: pcl_sq_make_sets -sets people output (X.pcd, X.people.json): the fully visible people; or a set
  without X.people.json (people_learn): then every person of X.gt.json, whatever its visibility;
  SEG_DIR: pcl_sq_segment output X.labels.pcd (its label field the segmentation's, input_label the truth).
A part "holds" a model part when it has at least half of that model part's points; pairs with fewer than 30
points in either part are not counted. Standard library only.
"""
import array
import glob
import json
import os
import statistics
import struct
import sys
from collections import Counter

PAIRS = [("upper_arm_1", "forearm_1"), ("upper_arm_2", "forearm_2"), ("thigh_1", "shank_1"), ("thigh_2", "shank_2")]


def lzf_decompress(data, size):
    out = bytearray(size)
    i = o = 0
    while i < len(data):
        ctrl = data[i]
        i += 1
        if ctrl < 32:
            out[o:o + ctrl + 1] = data[i:i + ctrl + 1]
            i += ctrl + 1
            o += ctrl + 1
        else:
            length = ctrl >> 5
            ref = o - ((ctrl & 0x1F) << 8) - 1
            if length == 7:
                length += data[i]
                i += 1
            ref -= data[i]
            i += 1
            for k in range(length + 2):
                out[o] = out[ref + k]
                o += 1
    return bytes(out)


def read_fields(path, wanted):
    """The named fields (4-byte unsigned integers) of a PCD file, as lists."""
    raw = open(path, "rb").read()
    header, pos = {}, 0
    while True:
        end = raw.index(b"\n", pos)
        line = raw[pos:end].decode()
        pos = end + 1
        if line.startswith("#") or not line.strip():
            continue
        key, *values = line.split()
        header[key] = values
        if key == "DATA":
            break
    fields, sizes = header["FIELDS"], [int(s) for s in header["SIZE"]]
    counts = [int(c) for c in header.get("COUNT", ["1"] * len(fields))]
    points = int(header["POINTS"][0])
    mode = header["DATA"][0]
    out = {}
    if mode == "ascii":
        rows = [line.split() for line in raw[pos:].decode().splitlines() if line.strip()]
        for name in wanted:
            c = sum(counts[:fields.index(name)])
            out[name] = [int(float(r[c])) for r in rows]
        return out
    if mode == "binary_compressed":
        compressed, size = struct.unpack("<II", raw[pos:pos + 8])
        body = lzf_decompress(raw[pos + 8:pos + 8 + compressed], size)
        offset = 0
        for name, s, c in zip(fields, sizes, counts):
            if name in wanted:
                a = array.array("I")
                a.frombytes(body[offset:offset + points * s])
                out[name] = a.tolist()
            offset += points * s * c
        return out
    stride = sum(s * c for s, c in zip(sizes, counts))
    for name in wanted:
        k = fields.index(name)
        start = sum(s * c for s, c in zip(sizes[:k], counts[:k]))
        out[name] = [struct.unpack_from("<I", raw, pos + p * stride + start)[0] for p in range(points)]
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    set_dir, seg_dir = sys.argv[1:]
    pairs, torso_share = Counter(), []
    files = sorted(glob.glob(os.path.join(set_dir, "*.people.json")))
    visibility = bool(files)
    if not visibility:
        files = sorted(glob.glob(os.path.join(set_dir, "*.gt.json")))
    for people_file in files:
        base = os.path.basename(people_file)
        name = base[: -len(".people.json")] if visibility else base[: -len(".gt.json")]
        fields = read_fields(os.path.join(seg_dir, name + ".labels.pcd"), ["label", "input_label"])
        by_truth = {}
        for seg, truth in zip(fields["label"], fields["input_label"]):
            by_truth.setdefault(truth, Counter())[seg] += 1
        if visibility:
            people = [p for p in json.load(open(people_file))["people"] if p["fully_visible"]]
        else:
            people = [o for o in json.load(open(people_file))["objects"] if o.get("model_name") == "human"]
        for person in people:
            labels = {p["name"]: p["label"] for p in person["parts"]}

            def largest(part):
                c = Counter(by_truth.get(labels[part], Counter()))
                total = sum(c.values())
                c.pop(0, None)
                if total < 30 or not c:
                    return None, 0.0
                seg, n = c.most_common(1)[0]
                return seg, n / total

            for upper, lower in PAIRS:
                su, fu = largest(upper)
                sl, fl = largest(lower)
                if su is None or sl is None:
                    continue
                if fu >= 0.5 and fl >= 0.5:
                    pairs["merged" if su == sl else "separate"] += 1
                else:
                    pairs["fragmented"] += 1
            seg, share = largest("torso")
            if seg is not None:
                torso_share.append(share)
    total = sum(pairs.values())
    print("limb pairs: %d separate, %d merged, %d fragmented (of %d); torso's largest piece: median %.2f of its "
          "points (%.2f-%.2f, %d torsos)" % (pairs["separate"], pairs["merged"], pairs["fragmented"], total,
                                             statistics.median(torso_share) if torso_share else 0.0,
                                             min(torso_share, default=0.0), max(torso_share, default=0.0),
                                             len(torso_share)))


if __name__ == "__main__":
    main()
