#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Calibrate reldisp with one known distance, and read several objects.

Someone stands at a known distance (here: the test source's figure, with
toed-in cameras, whose uncalibrated distances are wrong); after a second the
program emits reldisp's "calibrate" action signal with that distance, prints
the "reldisp-calibrated" message and the properties to save, and from then
on the distances are right.  It also prints every object of the "objects"
list once a second.

  calibrate.py                          # synthetic, figure at 2 m, 1 deg toe-in
  calibrate.py --distance 1.5 --check   # exits non-zero unless within 3 %
  calibrate.py --pipeline "v4l2src ... ! r.sink_left v4l2src ... ! r.sink_right reldisp name=r ... ! fakesink"

For live cameras: stand still (waving an arm) at --distance metres in front
of them; the calibration is taken --after seconds from the start.
"""

import argparse
import statistics
import sys

import gi

gi.require_version("Gst", "1.0")
from gi.repository import GLib, Gst  # noqa: E402

DEFAULT_PIPELINE = (
    "reldisptestsrc view=left scenario=stand distance={distance} "
    "convergence=1 num-buffers={frames} ! r.sink_left "
    "reldisptestsrc view=right scenario=stand distance={distance} "
    "convergence=1 num-buffers={frames} ! r.sink_right "
    "reldisp name=r baseline=0.08 hfov=60 smoothing=0.25 ! fakesink"
)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--distance", type=float, default=2.0,
                        help="the nearest object's true distance, metres")
    parser.add_argument("--after", type=float, default=1.0,
                        help="seconds of running time before calibrating")
    parser.add_argument("--frames", type=int, default=120,
                        help="frames of the test source (default: %(default)s)")
    parser.add_argument("--pipeline", help="a launch line with a reldisp "
                        "named r")
    parser.add_argument("--check", action="store_true",
                        help="exit non-zero unless the distances after the "
                        "calibration are within 3 %% of --distance")
    args = parser.parse_args()

    Gst.init(None)
    description = args.pipeline or DEFAULT_PIPELINE.format(
        distance=args.distance, frames=args.frames)
    pipeline = Gst.parse_launch(description)
    reldisp = pipeline.get_by_name("r")
    if reldisp is None:
        sys.exit("the pipeline needs a reldisp named r")

    loop = GLib.MainLoop()
    state = {"calibrated": False, "before": [], "after": [], "failed": None,
             "last_print": -1.0}

    def on_message(bus, message):
        t = message.type
        if t == Gst.MessageType.ELEMENT:
            s = message.get_structure()
            if s.get_name() == "reldisp-calibrated":
                print("calibrated at {:.2f} m on a disparity of {:.2f} px: "
                      "distance-scale {:.3f}, disparity-offset {:.3f}".format(
                          s.get_value("distance"), s.get_value("disparity"),
                          s.get_value("distance-scale"),
                          s.get_value("disparity-offset")))
                print("to save: reldisp distance-scale={:.4f} "
                      "disparity-offset={:.4f}".format(
                          reldisp.get_property("distance-scale"),
                          reldisp.get_property("disparity-offset")))
                return True
            if s.get_name() != "reldisp":
                return True
            seconds = s.get_value("running-time") / Gst.SECOND
            if s.get_value("valid") and s.has_field("distance"):
                state["after" if state["calibrated"] else "before"].append(
                    s.get_value("distance"))
            if seconds - state["last_print"] >= 1.0:
                state["last_print"] = seconds
                objects = ", ".join(
                    "#{} {}".format(
                        o.get_value("id"),
                        "{:.2f} m".format(o.get_value("distance"))
                        if o.get_value("valid") and o.has_field("distance")
                        else "not measured")
                    for o in s.get_value("objects"))
                print(f"{seconds:5.2f} s: {objects or 'no object'}")
            if not state["calibrated"] and seconds >= args.after:
                state["calibrated"] = True
                if not reldisp.emit("calibrate", args.distance):
                    state["failed"] = "calibrate returned FALSE"
        elif t == Gst.MessageType.WARNING:
            err, _ = message.parse_warning()
            print("warning:", err.message, file=sys.stderr)
        elif t == Gst.MessageType.ERROR:
            err, debug = message.parse_error()
            state["failed"] = f"{err.message} ({debug})"
            loop.quit()
        elif t == Gst.MessageType.EOS:
            loop.quit()
        return True

    bus = pipeline.get_bus()
    bus.add_signal_watch()
    bus.connect("message", on_message)
    pipeline.set_state(Gst.State.PLAYING)
    try:
        loop.run()
    finally:
        pipeline.set_state(Gst.State.NULL)
        bus.remove_signal_watch()

    if state["failed"]:
        sys.exit(state["failed"])
    for name in ("before", "after"):
        values = state[name]
        if values:
            print(f"median distance {name} calibration: "
                  f"{statistics.median(values):.3f} m over {len(values)} "
                  "frames")
    if args.check:
        after = state["after"]
        if not after:
            sys.exit("no distance measured after the calibration")
        error = abs(statistics.median(after) - args.distance) / args.distance
        if error > 0.03:
            sys.exit(f"after calibration the distance is off by "
                     f"{100 * error:.1f} %")


if __name__ == "__main__":
    main()
