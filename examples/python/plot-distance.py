#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Plot the distance reldisp measures over time, live and to a PNG.

Reads both the bus messages (for the distance) and each buffer's
GstRelDispCustomMeta (to show they agree), draws a live plot while the
pipeline runs when a display is available, and saves the plot and a CSV at
the end.

  plot-distance.py                                  # synthetic cameras
  plot-distance.py --left-file left.avi --right-file right.avi
  plot-distance.py --left /dev/video0 --right /dev/video2 --seconds 30
  plot-distance.py --no-live --png out.png --csv out.csv --frames 150
"""

import argparse
import csv
import os
import sys

import gi

gi.require_version("Gst", "1.0")
from gi.repository import GLib, Gst  # noqa: E402


def sources(args):
    if args.left_file and args.right_file:
        return [f"filesrc location={f} ! decodebin ! videoconvert"
                for f in (args.left_file, args.right_file)]
    if args.left and args.right:
        return [f"v4l2src device={d} ! videoconvert ! videoscale ! "
                "video/x-raw,width=640,height=480" for d in (args.left, args.right)]
    return [f"reldisptestsrc view={v} scenario={args.scenario} "
            f"num-buffers={args.frames}" for v in ("left", "right")]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--left", help="left camera device, e.g. /dev/video0 "
                        "(with --right; default: the test source)")
    parser.add_argument("--right", help="right camera device, e.g. /dev/video2")
    parser.add_argument("--left-file",
                        help="a recording of the left camera (with --right-file)")
    parser.add_argument("--right-file",
                        help="a recording of the right camera")
    parser.add_argument("--scenario", default="walk",
                        help="reldisptestsrc scenario when no camera is given "
                        "(default: %(default)s)")
    parser.add_argument("--frames", type=int, default=300,
                        help="frames of the test source (default: %(default)s)")
    parser.add_argument("--seconds", type=float, default=0,
                        help="stop after this long (live cameras)")
    parser.add_argument("--baseline", type=float, default=0.08,
                        help="distance between the cameras in metres "
                        "(default: %(default)s)")
    parser.add_argument("--hfov", type=float, default=60,
                        help="horizontal field of view in degrees "
                        "(default: %(default)s)")
    parser.add_argument("--png", default="distance.png",
                        help="where to write the plot (default: %(default)s)")
    parser.add_argument("--csv", default="distance.csv",
                        help="where to write one row per frame "
                        "(default: %(default)s)")
    parser.add_argument("--no-live", action="store_true",
                        help="no live window, only the files at the end")
    args = parser.parse_args()

    import matplotlib
    live = not args.no_live and bool(os.environ.get("DISPLAY"))
    if not live:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    Gst.init(None)
    left, right = sources(args)
    pipeline = Gst.parse_launch(
        f"{left} ! r.sink_left {right} ! r.sink_right "
        f"reldisp name=r baseline={args.baseline} hfov={args.hfov} "
        "output=left ! fakesink name=sink")

    times, distances, per_buffer = [], [], {}

    def on_buffer(_pad, info):
        meta = info.get_buffer().get_custom_meta("GstRelDispCustomMeta")
        if meta:
            s = meta.get_structure()
            per_buffer[info.get_buffer().pts] = s.get_value("valid")
        return Gst.PadProbeReturn.OK

    pipeline.get_by_name("sink").get_static_pad("sink").add_probe(
        Gst.PadProbeType.BUFFER, on_buffer)

    fig, ax = plt.subplots(figsize=(8, 4))
    line, = ax.plot([], [], ".", ms=3)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("distance (m)")
    ax.set_title("reldisp: distance of the moving object")
    if live:
        plt.ion()
        plt.show()

    loop = GLib.MainLoop()
    failure = []

    def on_message(_bus, message):
        if message.type == Gst.MessageType.ELEMENT:
            s = message.get_structure()
            if s.get_name() == "reldisp" and s.get_value("valid") and \
                    s.has_field("distance"):
                times.append(s.get_value("timestamp") / Gst.SECOND)
                distances.append(s.get_value("distance"))
        elif message.type == Gst.MessageType.ERROR:
            err, debug = message.parse_error()
            failure.append(f"{err.message} ({debug})")
            loop.quit()
        elif message.type == Gst.MessageType.EOS:
            loop.quit()

    def redraw():
        if times:
            line.set_data(times, distances)
            ax.relim()
            ax.autoscale_view()
            fig.canvas.draw_idle()
            fig.canvas.flush_events()
        return True

    bus = pipeline.get_bus()
    bus.add_signal_watch()
    bus.connect("message", on_message)
    if live:
        GLib.timeout_add(200, redraw)
    if args.seconds > 0:
        GLib.timeout_add(int(args.seconds * 1000), lambda: loop.quit())
    pipeline.set_state(Gst.State.PLAYING)
    try:
        loop.run()
    except KeyboardInterrupt:
        pass
    finally:
        pipeline.set_state(Gst.State.NULL)
        bus.remove_signal_watch()
    if failure:
        sys.exit("error: " + failure[0])

    redraw()
    fig.savefig(args.png, dpi=100)
    with open(args.csv, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["time_s", "distance_m"])
        writer.writerows(zip(times, distances))
    valid_buffers = sum(1 for v in per_buffer.values() if v)
    print(f"{len(per_buffer)} buffers ({valid_buffers} valid), "
          f"{len(distances)} distances; wrote {args.png} and {args.csv}")
    if not distances or valid_buffers != len(distances):
        sys.exit("the buffers and the messages disagree, or nothing was measured")


if __name__ == "__main__":
    main()
