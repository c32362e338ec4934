#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Makes the pictures of docs/ with the project itself (reldisptestsrc into
reldisp), so that they stay true to the code.

  GST_PLUGIN_PATH=build/gst /usr/bin/python3 examples/docs/make-pictures.py [OUT_DIR]
"""

import glob
import os
import shutil
import sys
import tempfile

import gi

gi.require_version("Gst", "1.0")
from gi.repository import Gst  # noqa: E402

TOP = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(TOP, "docs", "img")


def keep_last(name, tmp, description):
    """Plays description, which writes PNGs into tmp; keeps the last as
    OUT/name."""
    pipeline = Gst.parse_launch(description)
    pipeline.set_state(Gst.State.PLAYING)
    msg = pipeline.get_bus().timed_pop_filtered(
        120 * Gst.SECOND, Gst.MessageType.EOS | Gst.MessageType.ERROR)
    pipeline.set_state(Gst.State.NULL)
    if msg is None or msg.type == Gst.MessageType.ERROR:
        sys.exit(f"failed: {description}")
    last = sorted(glob.glob(os.path.join(tmp, "*.png")))[-1]
    shutil.copy(last, os.path.join(OUT, name))
    shutil.rmtree(tmp)
    print("wrote", os.path.join(OUT, name))


def frame(name, frames, src="", reldisp="", width=640, height=480):
    """Saves the last of `frames` output frames as OUT/name."""
    tmp = tempfile.mkdtemp()
    keep_last(name, tmp, (
        f"reldisptestsrc view=left num-buffers={frames} {src} ! "
        f"video/x-raw,width={width},height={height} ! r.sink_left "
        f"reldisptestsrc view=right num-buffers={frames} {src} ! "
        f"video/x-raw,width={width},height={height} ! r.sink_right "
        f"reldisp name=r baseline=0.08 hfov=60 {reldisp} ! videoconvert ! "
        f"pngenc ! multifilesink location={tmp}/%04d.png"))


def source_frame(name, frames, src):
    """Saves reldisptestsrc's left view, the last of `frames`, as OUT/name."""
    tmp = tempfile.mkdtemp()
    keep_last(name, tmp, (
        f"reldisptestsrc view=left num-buffers={frames} {src} ! "
        f"video/x-raw,width=640,height=480 ! videoconvert ! "
        f"pngenc ! multifilesink location={tmp}/%04d.png"))


def geometry():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    b, z, x = 0.6, 3.0, 0.25
    for cx, label in ((-b / 2, "left camera"), (b / 2, "right camera")):
        ax.plot([cx - 0.35, cx, cx + 0.35], [0.7, 0, 0.7], color="0.6", lw=1)
        ax.plot([cx, x], [0, z], color="tab:blue", lw=1)
        ax.plot([cx, cx], [0, z * 0.9], color="0.75", ls="--", lw=1)
        ax.text(cx, -0.25, label, ha="center")
        # Image plane at f = 0.5 and where the point lands on it.
        ax.plot([cx - 0.35, cx + 0.35], [0.5, 0.5], color="k", lw=2)
        u = cx + (x - cx) * 0.5 / z
        ax.plot([u], [0.5], "o", color="tab:red", ms=5)
    ax.plot([x], [z], "o", color="tab:blue", ms=8)
    ax.text(x + 0.05, z, "moving point at depth Z", va="center")
    ax.annotate("", xy=(b / 2, -0.45), xytext=(-b / 2, -0.45),
                arrowprops=dict(arrowstyle="<->"))
    ax.text(0, -0.58, "baseline B", ha="center")
    ax.text(-b / 2 - 0.42, 0.5, "f", va="center")
    ax.text(1.0, 0.55, "image planes: x_L - x_R = f·B/Z (disparity)\n"
            "f = (W/2) / tan(HFOV/2)\n"
            "relative distance (W/2)/d = Z·tan(HFOV/2)/B", fontsize=9)
    ax.set_xlim(-1.2, 2.6)
    ax.set_ylim(-0.75, 3.3)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("Parallel cameras: disparity is inversely proportional to depth")
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "camera-geometry.png"), dpi=100)
    print("wrote", os.path.join(OUT, "camera-geometry.png"))


def main():
    Gst.init(None)
    os.makedirs(OUT, exist_ok=True)
    geometry()
    frame("annotated-frame.png", 31)
    frame("motion-masks.png", 31, reldisp="output=motion")
    frame("two-figures.png", 31, src="scenario=two")
    # The crowd at t = 4.5 s, as the cameras see it.
    source_frame("crowd.png", 136, "scenario=crowd")
    # Tuning, before and after (the motion output shows what counts).
    noisy = "noise=5"
    frame("tuning-threshold-low.png", 16, noisy, "output=motion threshold=4", width=320, height=240)
    frame("tuning-threshold-auto.png", 16, noisy, "output=motion", width=320, height=240)
    frame("tuning-blur-0.png", 16, noisy,
          "output=motion blur-sigma=0 threshold=14", width=320, height=240)
    frame("tuning-blur-1.5.png", 16, noisy,
          "output=motion blur-sigma=1.5 threshold=14", width=320, height=240)
    frame("tuning-min-pixels-1.png", 16, "noise=4",
          "output=left min-pixels=1 threshold=9")
    frame("tuning-min-pixels-8.png", 16, "noise=4",
          "output=left min-pixels=8 threshold=9")
    frame("tuning-vertical-12.png", 31,
          "vertical-shift=20 scenario=stand distance=2", "output=left")
    frame("tuning-vertical-30.png", 31,
          "vertical-shift=20 scenario=stand distance=2",
          "output=left vertical-tolerance=30")
    frame("tuning-border.png", 12, "scenario=stand distance=0.75",
          "output=right")
    frame("tuning-convergence-uncorrected.png", 31,
          "convergence=1.5 scenario=stand distance=2", "output=left")
    frame("tuning-convergence-corrected.png", 31,
          "convergence=1.5 scenario=stand distance=2",
          "output=left disparity-offset=14.5")


if __name__ == "__main__":
    main()
