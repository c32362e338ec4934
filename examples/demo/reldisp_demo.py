#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""The main job: stereo distance from motion, on synthetic footage or cameras.

Without cameras it runs reldisptestsrc view=left and view=right (a person
walking between 0.7 m and 1.7 m in front of two cameras 8 cm apart, the
paper's first experiment) into reldisp and writes, in the output folder:

  reldisp-demo.avi   the annotated side-by-side video (MJPEG)
  reldisp-demo.csv   one row per frame: time, measured values, ground truth
  reldisp-demo.png   measured against true disparity and distance over time

and prints a one-line summary.  With LEFT and RIGHT set to two camera devices
(LEFT=/dev/video0 RIGHT=/dev/video2) it runs them live into a window instead.
"""

import argparse
import csv
import math
import os
import statistics
import sys

import gi

gi.require_version("Gst", "1.0")
from gi.repository import GLib, Gst  # noqa: E402

SYNTHETIC = (
    "reldisptestsrc view=left scenario={scenario} num-buffers={frames} "
    "post-messages=true name=truth {src_extra} ! "
    "video/x-raw,width={width},height={height},framerate=30/1 ! r.sink_left "
    "reldisptestsrc view=right scenario={scenario} num-buffers={frames} "
    "{src_extra} ! video/x-raw,width={width},height={height},framerate=30/1 ! "
    "r.sink_right "
    "reldisp name=r baseline={baseline} hfov={hfov} {reldisp_extra} ! "
)
RECORD = "videoconvert ! jpegenc quality=85 ! avimux ! filesink location={video}"
LIVE = (
    "v4l2src device={left} ! videoconvert ! videoscale ! "
    "video/x-raw,width=640,height=480 ! queue ! r.sink_left "
    "v4l2src device={right} ! videoconvert ! videoscale ! "
    "video/x-raw,width=640,height=480 ! queue ! r.sink_right "
    "reldisp name=r baseline={baseline} hfov={hfov} ! videoconvert ! "
    "autovideosink"
)


def run(description, on_element=None, until_eos=True):
    pipeline = Gst.parse_launch(description)
    loop = GLib.MainLoop()
    errors = []

    def on_message(_bus, message):
        if message.type == Gst.MessageType.ELEMENT and on_element:
            on_element(message)
        elif message.type == Gst.MessageType.ERROR:
            err, debug = message.parse_error()
            errors.append(f"{err.message}\n{debug}")
            loop.quit()
        elif message.type == Gst.MessageType.EOS:
            loop.quit()

    bus = pipeline.get_bus()
    bus.add_signal_watch()
    bus.connect("message", on_message)
    pipeline.set_state(Gst.State.PLAYING)
    try:
        loop.run()
    except KeyboardInterrupt:
        pass
    finally:
        pipeline.set_state(Gst.State.NULL)
        bus.remove_signal_watch()
    if errors:
        sys.exit("pipeline error: " + errors[0])


def collect(description):
    """Runs a synthetic pipeline; returns rows joining measurement and truth."""
    measured, truth = {}, {}

    def on_element(message):
        s = message.get_structure()
        if s.get_name() == "reldisp":
            measured[s.get_value("timestamp")] = {
                "valid": bool(s.get_value("valid")),
                "disparity": s.get_value("disparity"),
                "leftmost_valid": bool(s.get_value("leftmost-valid")),
                "leftmost_disparity": s.get_value("leftmost-disparity"),
                "rightmost_valid": bool(s.get_value("rightmost-valid")),
                "rightmost_disparity": s.get_value("rightmost-disparity"),
                "distance": (s.get_value("distance")
                             if s.has_field("distance") else math.nan),
                "vertical_offset": s.get_value("vertical-offset"),
                "brightness_change": bool(s.get_value("brightness-change")),
                "state": s.get_value("state"),
            }
        elif s.get_name() == "reldisptestsrc":
            truth[s.get_value("timestamp")] = {
                "true_depth": s.get_value("depth"),
                "true_disparity": s.get_value("disparity"),
                "true_leftmost_disparity": s.get_value("leftmost-disparity"),
                "true_rightmost_disparity": s.get_value("rightmost-disparity"),
            }

    run(description, on_element)
    rows = []
    for ts in sorted(measured):
        if ts in truth:
            rows.append({"time_s": ts / Gst.SECOND, **measured[ts],
                         **truth[ts]})
    return rows


def pearson(xs, ys):
    if len(xs) < 3:
        return math.nan
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    sxx = sum((x - mx) ** 2 for x in xs)
    syy = sum((y - my) ** 2 for y in ys)
    return sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else math.nan


def summarise(rows):
    valid = [r for r in rows if r["valid"]]
    d_err = [abs(r["disparity"] - r["true_disparity"]) for r in valid]
    z_err = [abs(r["distance"] - r["true_depth"]) / r["true_depth"]
             for r in valid if math.isfinite(r["distance"])]
    return {
        "frames": len(rows),
        "valid": len(valid),
        "median_disparity_error": statistics.median(d_err) if d_err else math.nan,
        "median_distance_error": statistics.median(z_err) if z_err else math.nan,
        "distance_correlation": pearson(
            [r["distance"] for r in valid if math.isfinite(r["distance"])],
            [r["true_depth"] for r in valid if math.isfinite(r["distance"])]),
    }


def write_csv(rows, path):
    fields = ["time_s", "valid", "disparity", "leftmost_valid",
              "leftmost_disparity", "rightmost_valid", "rightmost_disparity",
              "distance", "vertical_offset", "brightness_change", "state",
              "true_depth",
              "true_disparity", "true_leftmost_disparity",
              "true_rightmost_disparity"]
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        for r in rows:
            writer.writerow({k: r[k] for k in fields})


def plot(rows, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = [r["time_s"] for r in rows]
    valid = [r for r in rows if r["valid"]]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    ax1.plot(t, [r["true_disparity"] for r in rows], color="0.6", lw=2,
             label="true disparity")
    ax1.plot([r["time_s"] for r in valid], [r["disparity"] for r in valid],
             ".", ms=3, color="tab:blue", label="measured (reldisp)")
    ax1.set_ylabel("disparity (px)")
    ax1.legend(loc="upper right")
    ax1.set_title(title)
    ax2.plot(t, [r["true_depth"] for r in rows], color="0.6", lw=2,
             label="true distance")
    ax2.plot([r["time_s"] for r in valid], [r["distance"] for r in valid],
             ".", ms=3, color="tab:orange", label="measured (reldisp)")
    ax2.set_ylabel("distance (m)")
    ax2.set_xlabel("time (s)")
    ax2.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder")
    parser.add_argument("--frames", type=int, default=360,
                        help="frames to run (default: %(default)s)")
    parser.add_argument("--scenario", default="walk",
                        help="reldisptestsrc scenario (default: %(default)s)")
    parser.add_argument("--width", type=int, default=640,
                        help="frame width in pixels (default: %(default)s)")
    parser.add_argument("--height", type=int, default=480,
                        help="frame height in pixels (default: %(default)s)")
    parser.add_argument("--no-video", action="store_true",
                        help="do not write the annotated video")
    args = parser.parse_args()
    Gst.init(None)

    left, right = os.environ.get("LEFT"), os.environ.get("RIGHT")
    if left or right:
        if not (left and right):
            sys.exit("set both LEFT and RIGHT to camera devices")
        print(f"live: {left} and {right}; close the window or press Ctrl-C")
        run(LIVE.format(left=left, right=right, baseline=0.08, hfov=60))
        return

    os.makedirs(args.out, exist_ok=True)
    video = os.path.join(args.out, "reldisp-demo.avi")
    sink = "fakesink" if args.no_video else RECORD.format(video=video)
    description = SYNTHETIC.format(
        scenario=args.scenario, frames=args.frames, width=args.width,
        height=args.height, baseline=0.08, hfov=60, src_extra="",
        reldisp_extra="") + sink
    rows = collect(description)
    if not rows:
        sys.exit("no measurements were made")
    csv_path = os.path.join(args.out, "reldisp-demo.csv")
    png_path = os.path.join(args.out, "reldisp-demo.png")
    write_csv(rows, csv_path)
    plot(rows, png_path, f"reldisp on reldisptestsrc scenario={args.scenario}"
         " (8 cm baseline, 60° HFOV)")
    s = summarise(rows)
    print(f"reldisp demo: {s['frames']} frames, {s['valid']} valid; median "
          f"|disparity error| {s['median_disparity_error']:.2f} px; median "
          f"distance error {100 * s['median_distance_error']:.1f} %; "
          f"distance vs truth r = {s['distance_correlation']:.3f}")
    written = [csv_path, png_path] + ([] if args.no_video else [video])
    print("wrote " + ", ".join(written))


if __name__ == "__main__":
    main()
