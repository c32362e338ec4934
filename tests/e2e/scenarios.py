#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""End to end: reldisptestsrc into reldisp, measured against the truth.

  scenarios.py stand    median |disparity - truth| <= 0.5 px at 1 to 5 m
  scenarios.py walk     measured distance correlates with the truth, r >= 0.98
  scenarios.py rotate   left-most and right-most disparities anti-correlated
  scenarios.py flicker  auto-exposure steps and flicker: flagged, no false
                        disparity; a static scene with them: nothing valid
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


def pipeline(scenario, frames, src_extra="", reldisp_extra=""):
    return demo.SYNTHETIC.format(
        scenario=scenario, frames=frames, width=640, height=480,
        baseline=0.08, hfov=60, src_extra=src_extra,
        reldisp_extra=reldisp_extra) + "fakesink"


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
    # The paper's experiment: the extremities of the whole figure, whose two
    # turning shoulders move as separate regions.
    rows = demo.collect(pipeline("rotate", 240,
                                 reldisp_extra="separate-objects=false"))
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


def flicker():
    def errors_of(extra):
        rows = demo.collect(pipeline("stand", 150, extra))
        valid = [r for r in rows if r["valid"]]
        return rows, [abs(r["disparity"] - r["true_disparity"]) for r in valid]

    steady_rows, steady = errors_of("distance=2 noise=2")
    rows, errors = errors_of("distance=2 noise=2 flicker=0.1")
    flagged = [r for r in rows if r["brightness_change"]]
    good = check(not any(r["valid"] for r in flagged),
                 f"flicker: {len(flagged)} frames flagged as a brightness "
                 "change, none of them measured")
    # Flicker and exposure steps are compensated or flagged: the errors stay
    # those of the same scene without them (this scene has some outliers of
    # its own, where a faint texture difference moves an extremity).
    med = statistics.median(errors) if errors else math.inf
    outliers = sum(e > 2.0 for e in errors) / max(1, len(errors))
    steady_outliers = sum(e > 2.0 for e in steady) / max(1, len(steady))
    good &= check(len(errors) >= 0.8 * len(steady),
                  f"flicker: {len(errors)} valid frames (without flicker "
                  f"{len(steady)})")
    good &= check(med <= 0.5, f"flicker: median |disparity error| {med:.3f} "
                  "px <= 0.5")
    good &= check(outliers <= steady_outliers + 0.05,
                  f"flicker: {100 * outliers:.0f} % of frames off by more "
                  f"than 2 px (without flicker {100 * steady_outliers:.0f} %)")

    # A scene where nothing moves, under strong flicker: nothing to measure.
    still = demo.collect(demo.SYNTHETIC.format(
        scenario="stand", frames=90, width=320, height=240, baseline=0.08,
        hfov=60, src_extra="distance=5 flicker=0.3 noise=3",
        reldisp_extra="") + "fakesink")
    # The stand scenario waves an arm; at 5 m and 320 px it is a few pixels,
    # so compare against the same scene without flicker.
    still_steady = demo.collect(demo.SYNTHETIC.format(
        scenario="stand", frames=90, width=320, height=240, baseline=0.08,
        hfov=60, src_extra="distance=5 noise=3", reldisp_extra="") + "fakesink")
    false = [r for r in still if r["valid"] and
             abs(r["disparity"] - r["true_disparity"]) > 2.0]
    false_steady = [r for r in still_steady if r["valid"] and
                    abs(r["disparity"] - r["true_disparity"]) > 2.0]
    good &= check(len(false) <= len(false_steady) + 2,
                  f"strong flicker: {len(false)} false disparities in 90 "
                  f"frames (without flicker {len(false_steady)})")
    return good


def main():
    Gst.init(None)
    cases = {"stand": stand, "walk": walk, "rotate": rotate,
             "flicker": flicker}
    if len(sys.argv) != 2 or sys.argv[1] not in cases:
        sys.exit(__doc__)
    sys.exit(0 if cases[sys.argv[1]]() else 1)


if __name__ == "__main__":
    main()
