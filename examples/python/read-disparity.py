#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Read reldisp's measurement from each buffer and from the bus, in Python.

Each output buffer of reldisp carries a GstCustomMeta named
"GstRelDispCustomMeta" whose structure holds the same fields as the
"reldisp" element message.  This program reads both and prints one line per
frame.

  read-disparity.py                 # synthetic footage, 60 frames
  read-disparity.py --frames 200 --expect 8
  read-disparity.py --pipeline "v4l2src device=/dev/video0 ! ... ! r.sink_left ..."

With --expect D it exits non-zero unless every valid per-buffer disparity
is within 0.25 px of D and matches the bus message for the same frame.
"""

import argparse
import sys

import gi

gi.require_version("Gst", "1.0")
from gi.repository import GLib, Gst  # noqa: E402

DEFAULT_PIPELINE = (
    "videotestsrc pattern=ball num-buffers={frames} ! "
    "video/x-raw,width=648,height=480 ! tee name=t "
    "t. ! queue ! videocrop right=8 ! r.sink_left "
    "t. ! queue ! videocrop left=8 ! r.sink_right "
    "reldisp name=r baseline=0.08 hfov=60 ! fakesink name=sink"
)
META_NAME = "GstRelDispCustomMeta"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=60,
                        help="frames of the test source (default: %(default)s)")
    parser.add_argument("--pipeline", help="a launch line with a reldisp "
                        "named r and a sink named sink")
    parser.add_argument("--expect", type=float,
                        help="the disparity every valid frame must show")
    args = parser.parse_args()

    Gst.init(None)
    description = args.pipeline or DEFAULT_PIPELINE.format(frames=args.frames)
    pipeline = Gst.parse_launch(description)
    reldisp = pipeline.get_by_name("r")
    sink = pipeline.get_by_name("sink")
    if reldisp is None or sink is None:
        sys.exit("the pipeline needs a reldisp named r and a sink named sink")

    from_buffers = {}
    from_bus = {}

    def on_buffer(pad, info):
        buf = info.get_buffer()
        meta = buf.get_custom_meta(META_NAME)
        if meta is None:
            print(f"buffer at {buf.pts} has no {META_NAME}", file=sys.stderr)
            from_buffers[buf.pts] = None
            return Gst.PadProbeReturn.OK
        s = meta.get_structure()
        from_buffers[buf.pts] = (s.get_value("valid"),
                                 s.get_value("disparity"))
        return Gst.PadProbeReturn.OK

    sink.get_static_pad("sink").add_probe(Gst.PadProbeType.BUFFER, on_buffer)

    loop = GLib.MainLoop()
    failure = []

    def on_message(bus, message):
        if message.type == Gst.MessageType.ELEMENT:
            s = message.get_structure()
            if s.get_name() == "reldisp":
                ts = s.get_value("timestamp")
                from_bus[ts] = (s.get_value("valid"), s.get_value("disparity"))
                distance = (s.get_value("distance")
                            if s.has_field("distance") else None)
                box = s.get_value("left-box") if s.has_field("left-box") else None
                print(f"{ts / Gst.SECOND:8.3f} s  valid={int(s.get_value('valid'))}"
                      f"  disparity={s.get_value('disparity'):7.3f} px"
                      + (f"  distance={distance:.3f} m" if distance else "")
                      + (f"  left-box={[round(v, 1) for v in box]}" if box else ""))
        elif message.type == Gst.MessageType.ERROR:
            err, debug = message.parse_error()
            failure.append(f"{err.message} ({debug})")
            loop.quit()
        elif message.type == Gst.MessageType.EOS:
            loop.quit()

    bus = pipeline.get_bus()
    bus.add_signal_watch()
    bus.connect("message", on_message)
    pipeline.set_state(Gst.State.PLAYING)
    try:
        loop.run()
    finally:
        pipeline.set_state(Gst.State.NULL)
        bus.remove_signal_watch()

    if failure:
        sys.exit("error: " + failure[0])
    valid = [v for v in from_buffers.values() if v and v[0]]
    print(f"{len(from_buffers)} buffers read, {len(valid)} with a valid "
          f"disparity")
    if args.expect is not None:
        problems = []
        if None in from_buffers.values():
            problems.append("a buffer had no meta")
        if len(valid) < len(from_buffers) // 2:
            problems.append("fewer than half the buffers were valid")
        for pts, value in from_buffers.items():
            if value and value[0] and abs(value[1] - args.expect) > 0.25:
                problems.append(f"disparity {value[1]:.3f} at {pts}")
            if from_bus.get(pts) != value:
                problems.append(f"buffer and message differ at {pts}: "
                                f"{value} vs {from_bus.get(pts)}")
        if problems:
            sys.exit("check failed: " + "; ".join(problems[:5]))
        print("check passed")


if __name__ == "__main__":
    main()
