#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""End to end on real camera footage: clips from Debian's opencv-doc, made
into stereo pairs by cropping two views from each frame, the right one SHIFT
px further right, so every moving point has the disparity SHIFT.

Every valid extremity pair is compared with SHIFT: the first figure is the
pairs off by more than 1 px (a mover paired with another, an extremity from
something the other view does not show), then how many objects are found.

  footage.py vtest SHIFT   people walking across a plaza (768x576, MPEG-4):
                           >= 99.9 % of pairs within 1 px, >= 1 valid object
                           a frame on average
  footage.py tree SHIFT    a hand at a window (320x240, Cinepak, 4.5 s):
                           >= 99.9 % within 1 px, >= 15 pairs
  footage.py vtest-paper SHIFT   separate-objects=false, the paper's method:
                           reported, not checked against the targets above

The clips are in RELDISP_FOOTAGE_DIR (tests/fetch-footage.sh puts them
there; ./run.sh test runs it).
"""

import os
import sys

import gi

gi.require_version("Gst", "1.0")
from gi.repository import Gst  # noqa: E402
from messages import element_messages  # noqa: E402

# The views leave this many columns of the frame out, so that every shift
# up to it has views of one width.
MARGIN = 64
CLIPS = {
    "vtest": ("vtest.avi", "avdec_msmpeg4", {"objects_per_frame": 1.0}),
    "tree": ("tree.avi", "avdec_cinepak", {"pairs": 15}),
}
WITHIN_PX = 1.0
GROSS_PX = 5.0
SHARE_WITHIN = 0.999


def pipeline(path, decoder, shift, reldisp_extra=""):
    return (
        f"filesrc location={path} ! avidemux ! {decoder} ! videoconvert ! "
        "video/x-raw,format=GRAY8 ! tee name=t "
        f"t. ! queue ! videocrop right={MARGIN} ! r.sink_left "
        f"t. ! queue ! videocrop left={shift} right={MARGIN - shift} ! "
        f"r.sink_right reldisp name=r {reldisp_extra} ! fakesink")


def measure(description, shift):
    frames = objects = pairs = off = gross = 0
    worst = []
    for s in element_messages(description):
        if s.get_name() != "reldisp" or s.get_value("state") != "analysed":
            continue
        frames += 1
        for o in s.get_value("objects") or []:
            if not o.get_value("valid"):
                continue
            objects += 1
            for side in ("leftmost", "rightmost"):
                if not o.get_value(side + "-valid"):
                    continue
                error = abs(o.get_value(side + "-disparity") - shift)
                pairs += 1
                off += error > WITHIN_PX
                gross += error > GROSS_PX
                if error > WITHIN_PX:
                    worst.append((round(error, 1), frames, side))
    return {"frames": frames, "objects": objects, "pairs": pairs,
            "off": off, "gross": gross, "worst": sorted(worst)[-5:]}


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    case, shift = sys.argv[1], int(sys.argv[2])
    paper = case.endswith("-paper")
    clip = case[:-len("-paper")] if paper else case
    if clip not in CLIPS or not 0 < shift <= MARGIN:
        sys.exit(__doc__)
    name, decoder, target = CLIPS[clip]
    folder = os.environ.get("RELDISP_FOOTAGE_DIR", "")
    path = os.path.join(folder, name)
    if not os.path.isfile(path):
        sys.exit(f"FAILED: {path} is missing: run tests/fetch-footage.sh "
                 f"{folder or 'DIR'} (./run.sh test does)")
    Gst.init(None)
    extra = "separate-objects=false" if paper else ""
    m = measure(pipeline(path, decoder, shift, extra), shift)
    within = 1.0 - m["off"] / m["pairs"] if m["pairs"] else 0.0
    print(f"{case} shift {shift}: {m['frames']} frames, {m['objects']} valid "
          f"objects ({m['objects'] / max(m['frames'], 1):.2f} a frame), "
          f"{m['pairs']} pairs, {m['off']} off by > {WITHIN_PX:g} px "
          f"({100 * within:.2f} % within), {m['gross']} by > {GROSS_PX:g} px;"
          f" worst {m['worst']}", flush=True)
    if paper:
        sys.exit(0 if m["pairs"] > 0 else "FAILED: no pair measured")
    good = True
    if within < SHARE_WITHIN:
        print(f"FAILED: {100 * within:.2f} % of pairs within "
              f"{WITHIN_PX:g} px, below {100 * SHARE_WITHIN:g} %")
        good = False
    if "objects_per_frame" in target and (
            m["objects"] < target["objects_per_frame"] * m["frames"]):
        print(f"FAILED: fewer than {target['objects_per_frame']:g} valid "
              "objects a frame")
        good = False
    if "pairs" in target and m["pairs"] < target["pairs"]:
        print(f"FAILED: fewer than {target['pairs']} pairs measured")
        good = False
    sys.exit(0 if good else 1)


if __name__ == "__main__":
    main()
