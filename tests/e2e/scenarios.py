#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""End to end: reldisptestsrc into reldisp, measured against the truth.

  scenarios.py stand    median |disparity - truth| <= 0.5 px at 1 to 5 m
  scenarios.py walk     measured distance correlates with the truth, r >= 0.98
  scenarios.py rotate   left-most and right-most disparities anti-correlated
"""

import importlib.util
import math
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location(
    "reldisp_demo", os.path.join(HERE, "..", "..", "examples", "demo",
                                 "reldisp_demo.py"))
demo = importlib.util.module_from_spec(spec)
spec.loader.exec_module(demo)
Gst = demo.Gst


def pipeline(scenario, frames, src_extra=""):
    return demo.SYNTHETIC.format(
        scenario=scenario, frames=frames, width=640, height=480,
        baseline=0.08, hfov=60, src_extra=src_extra,
        reldisp_extra="") + "fakesink"


def check(condition, message):
    print(("ok: " if condition else "FAILED: ") + message)
    return condition


def stand():
    good = True
    for distance in (1.0, 2.0, 3.0, 4.0, 5.0):
        rows = demo.collect(pipeline("stand", 24, f"distance={distance}"))
        valid = [r for r in rows if r["valid"]]
        errors = [abs(r["disparity"] - r["true_disparity"]) for r in valid]
        med = statistics.median(errors) if errors else math.inf
        good &= check(len(valid) >= len(rows) // 2,
                      f"stand {distance} m: {len(valid)} of {len(rows)} valid")
        good &= check(med <= 0.5, f"stand {distance} m: median |disparity "
                      f"error| {med:.3f} px <= 0.5 (truth "
                      f"{rows[0]['true_disparity']:.2f} px)")
    return good


def walk():
    rows = demo.collect(pipeline("walk", 240))
    s = demo.summarise(rows)
    good = check(s["valid"] >= 0.8 * s["frames"],
                 f"walk: {s['valid']} of {s['frames']} valid")
    good &= check(s["distance_correlation"] >= 0.98,
                  f"walk: distance vs truth r = {s['distance_correlation']:.4f}"
                  " >= 0.98")
    return good


def rotate():
    rows = demo.collect(pipeline("rotate", 240))
    both = [r for r in rows if r["leftmost_valid"] and r["rightmost_valid"]]
    r = demo.pearson([x["leftmost_disparity"] for x in both],
                     [x["rightmost_disparity"] for x in both])
    rt = demo.pearson([x["true_leftmost_disparity"] for x in rows],
                      [x["true_rightmost_disparity"] for x in rows])
    good = check(len(both) >= 0.5 * len(rows),
                 f"rotate: {len(both)} of {len(rows)} frames with both pairs")
    good &= check(r < -0.5, f"rotate: left-most vs right-most disparity "
                  f"r = {r:.3f} < -0.5 (truth r = {rt:.3f})")
    return good


def main():
    Gst.init(None)
    cases = {"stand": stand, "walk": walk, "rotate": rotate}
    if len(sys.argv) != 2 or sys.argv[1] not in cases:
        sys.exit(__doc__)
    sys.exit(0 if cases[sys.argv[1]]() else 1)


if __name__ == "__main__":
    main()
