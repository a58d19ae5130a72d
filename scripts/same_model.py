#!/usr/bin/env python3
"""same_model.py committed.json learned.json: prints "yes" when the two object models agree in everything but their
descriptions (floats to 9 decimals), else "NO". Used to check that relearning reproduces a committed model."""
import json
import sys


def norm(x):
    if isinstance(x, dict):
        return {k: norm(v) for k, v in x.items() if k != "description"}
    if isinstance(x, list):
        return [norm(v) for v in x]
    if isinstance(x, float):
        return round(x, 9)
    return x


if len(sys.argv) != 3:
    sys.exit("usage: same_model.py committed.json learned.json")
a, b = (norm(json.load(open(p))) for p in sys.argv[1:3])
print("yes" if a == b else "NO")
