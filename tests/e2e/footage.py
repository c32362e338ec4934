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

Two cameras are never one camera cropped twice; these views of vtest differ
as two webcams' do, each on its own, and are held to >= 99.5 % of pairs
within 1 px (and >= 1 valid object a frame):

  footage.py vtest-mjpeg SHIFT       each view JPEG-compressed on its own
                                     (quality 85 left, 50 right)
  footage.py vtest-exposure SHIFT    the right view brighter and flatter
                                     (another camera's exposure)
  footage.py vtest-misaligned SHIFT  the right view 2 px higher, nothing
                                     set: reldisp estimates the offset and
                                     uses it
  footage.py vtest-locked SHIFT      the same with vertical-offset=2 set by
                                     hand and estimate-vertical-offset=false
  footage.py vtest-webcams SHIFT     compressed, exposed and misaligned at
                                     once, nothing set

In every case the messages' vertical-offset-estimate, once known, is within
0.5 px of the views' true offset (0, or 2 where misaligned), and on vtest
known in half the frames or more.

In every case other than the paper's, no pair may be off by more than 5 px:
one such pair is a walker reported at a distance where nothing is.

The clips are in RELDISP_FOOTAGE_DIR (tests/fetch-footage.sh puts them
there; ./run.sh test runs it).
"""

import os
import sys

import gi

gi.require_version("Gst", "1.0")
from gi.repository import Gst  # noqa: E402
from messages import element_messages  # noqa: E402
from webcam import codec_jpeg  # noqa: E402

# The views leave this many columns of the frame out, so that every shift
# up to it has views of one width.
MARGIN = 64
CLIPS = {
    "vtest": ("vtest.avi", "avdec_msmpeg4",
              {"objects_per_frame": 1.0, "estimated_share": 0.5}),
    # The hand is cut by the picture's bottom edge: its top edge alone
    # gives the vertical offset, and at some shifts nothing does.
    "tree": ("tree.avi", "avdec_cinepak", {"pairs": 15,
                                           "estimated_share": 0.0}),
}
WITHIN_PX = 1.0
ESTIMATE_WITHIN_PX = 0.5
GROSS_PX = 5.0
SHARE_WITHIN = 0.999
SHARE_WITHIN_UNEQUAL = 0.995

# How each unequal case treats the views: the left view's and the right
# view's chain before the crop, each view's extra crop, reldisp's
# properties, and how much lower the left view lies (px).
EXPOSURE = "videobalance brightness=0.06 contrast=0.85 ! videoconvert ! "
MISALIGNED = {"left_crop": "bottom=2", "right_crop": "top=2", "offset": 2.0}
UNEQUAL = {
    "mjpeg": {"left": codec_jpeg(85), "right": codec_jpeg(50)},
    "exposure": {"right": "videoconvert ! " + EXPOSURE},
    "misaligned": MISALIGNED,
    "locked": {**MISALIGNED,
               "reldisp": "vertical-offset=2 estimate-vertical-offset=false"},
    "webcams": {**MISALIGNED, "left": codec_jpeg(85),
                "right": codec_jpeg(50) + EXPOSURE},
}


def pipeline(path, decoder, shift, views=None):
    views = views or {}
    gray = "videoconvert ! video/x-raw,format=GRAY8 ! "
    return (
        f"filesrc location={path} ! avidemux ! {decoder} ! tee name=t "
        f"t. ! queue ! {views.get('left', '')}{gray}"
        f"videocrop right={MARGIN} {views.get('left_crop', '')} ! r.sink_left "
        f"t. ! queue ! {views.get('right', '')}{gray}"
        f"videocrop left={shift} right={MARGIN - shift} "
        f"{views.get('right_crop', '')} ! r.sink_right "
        f"reldisp name=r {views.get('reldisp', '')} ! fakesink")


def measure(description, shift, offset):
    frames = objects = pairs = off = gross = 0
    estimated = estimate_off = 0
    # Held objects (not measured this frame, listed at their last depth).
    held = held_off = held_gross = 0
    worst = []
    for s in element_messages(description):
        if s.get_name() != "reldisp" or s.get_value("state") != "analysed":
            continue
        frames += 1
        if s.has_field("vertical-offset-estimate"):
            estimated += 1
            estimate_off += abs(s.get_value("vertical-offset-estimate")
                                - offset) > ESTIMATE_WITHIN_PX
        for o in s.get_value("objects") or []:
            if o.get_value("held"):
                error = abs(o.get_value("disparity") - shift)
                held += 1
                held_off += error > WITHIN_PX
                held_gross += error > GROSS_PX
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
            "off": off, "gross": gross, "worst": sorted(worst)[-5:],
            "estimated": estimated, "estimate_off": estimate_off,
            "held": held, "held_off": held_off, "held_gross": held_gross}


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    case, shift = sys.argv[1], int(sys.argv[2])
    clip, _, variant = case.partition("-")
    paper = variant == "paper"
    views = {"reldisp": "separate-objects=false"} if paper else UNEQUAL.get(
        variant)
    if (clip not in CLIPS or (variant and views is None)
            or not 0 < shift <= MARGIN):
        sys.exit(__doc__)
    name, decoder, target = CLIPS[clip]
    folder = os.environ.get("RELDISP_FOOTAGE_DIR", "")
    path = os.path.join(folder, name)
    if not os.path.isfile(path):
        sys.exit(f"FAILED: {path} is missing: run tests/fetch-footage.sh "
                 f"{folder or 'DIR'} (./run.sh test does)")
    Gst.init(None)
    offset = (views or {}).get("offset", 0.0)
    m = measure(pipeline(path, decoder, shift, views), shift, offset)
    within = 1.0 - m["off"] / m["pairs"] if m["pairs"] else 0.0
    print(f"{case} shift {shift}: {m['frames']} frames, {m['objects']} valid "
          f"objects ({m['objects'] / max(m['frames'], 1):.2f} a frame), "
          f"{m['pairs']} pairs, {m['off']} off by > {WITHIN_PX:g} px "
          f"({100 * within:.2f} % within), {m['gross']} by > {GROSS_PX:g} px;"
          f" worst {m['worst']}; vertical offset estimated in "
          f"{m['estimated']} frames, {m['estimate_off']} more than "
          f"{ESTIMATE_WITHIN_PX:g} px from {offset:g}; {m['held']} held "
          f"objects, {m['held_off']} off by > {WITHIN_PX:g} px, "
          f"{m['held_gross']} by > {GROSS_PX:g} px", flush=True)
    if paper:
        sys.exit(0 if m["pairs"] > 0 else "FAILED: no pair measured")
    good = True
    if m["estimate_off"]:
        print(f"FAILED: the vertical offset estimate is off in "
              f"{m['estimate_off']} of {m['estimated']} frames")
        good = False
    if m["estimated"] < target["estimated_share"] * m["frames"]:
        print(f"FAILED: the vertical offset is known in {m['estimated']} "
              f"of {m['frames']} frames only")
        good = False
    if m["gross"]:
        print(f"FAILED: {m['gross']} pairs off by more than {GROSS_PX:g} px")
        good = False
    if m["held_gross"]:
        print(f"FAILED: {m['held_gross']} held objects off by more than "
              f"{GROSS_PX:g} px")
        good = False
    share = SHARE_WITHIN_UNEQUAL if variant else SHARE_WITHIN
    if within < share:
        print(f"FAILED: {100 * within:.2f} % of pairs within "
              f"{WITHIN_PX:g} px, below {100 * share:g} %")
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
