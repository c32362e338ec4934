#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""End to end: what two real webcams do to the pictures, against the truth.

Both views go through a codec; the right camera is 25 % brighter and twice
as noisy as the left one.  Every valid object is matched to the figure
nearest in disparity: one off by more than 5 px is a gross error (a pair
that is not there), counted before any median.

  webcam.py mjpeg       jpegenc quality 50, 75, 90: >= 85 % of frames valid,
                        median error <= 0.5 px, distance <= 5 %
  webcam.py mjpeg-still nothing moves, 1000 frames per quality: no valid report
  webcam.py mixed       a colour MJPEG camera beside a grey raw one: as mjpeg
  webcam.py h264        x264enc at 1 Mbit/s: as mjpeg, and its still scene
  webcam.py distortion  a barrel lens (k1 = -0.2): distance error in the outer
                        fifth of the picture <= 3 % with k1 set
"""

import math
import statistics
import sys

import gi

gi.require_version("Gst", "1.0")
from gi.repository import Gst  # noqa: E402
from messages import element_messages  # noqa: E402

WIDTH, HEIGHT = 640, 480
BASELINE, HFOV = 0.08, 60
CAPS = f"video/x-raw,format=GRAY8,width={WIDTH},height={HEIGHT},framerate=30/1"
# Two webcams that do not agree: the right one brighter and noisier.
LEFT_CAMERA = "noise=2"
RIGHT_CAMERA = "noise=4 gain=1.25"
GROSS_PX = 5.0


def codec_jpeg(quality):
    return (f"videoconvert ! jpegenc quality={quality} ! jpegdec ! "
            "videoconvert ! ")


def codec_h264(kbits):
    return (f"videoconvert ! x264enc bitrate={kbits} speed-preset=veryfast "
            "tune=zerolatency key-int-max=60 ! avdec_h264 ! videoconvert ! ")


def pipeline(scenario, frames, codec, src_extra="", reldisp_extra="",
             left=LEFT_CAMERA, right=RIGHT_CAMERA, right_codec=None,
             left_caps=CAPS):
    right_codec = codec if right_codec is None else right_codec
    return (
        f"reldisptestsrc view=left scenario={scenario} num-buffers={frames} "
        f"post-messages=true {src_extra} {left} ! {left_caps} ! {codec} "
        "r.sink_left "
        f"reldisptestsrc view=right scenario={scenario} num-buffers={frames} "
        f"{src_extra} {right} ! {CAPS} ! {right_codec} r.sink_right "
        f"reldisp name=r baseline={BASELINE} hfov={HFOV} {reldisp_extra} ! "
        "fakesink")


def run(description):
    """Frames as (measurement, truth figures), joined on the timestamp."""
    measured, truth = {}, {}
    for s in element_messages(description):
        if s.get_name() == "reldisp":
            objects = []
            for o in s.get_value("objects") or []:
                if o.get_value("valid"):
                    objects.append({
                        "disparity": o.get_value("disparity"),
                        "distance": o.get_value("distance"),
                        "box": list(o.get_value("left-box")),
                    })
            measured[s.get_value("timestamp")] = {
                "valid": bool(s.get_value("valid")),
                "objects": objects,
            }
        elif s.get_name() == "reldisptestsrc":
            truth[s.get_value("timestamp")] = [
                {"disparity": f.get_value("disparity"),
                 "depth": f.get_value("depth")}
                for f in s.get_value("figures")]
    return [(measured[t], truth[t]) for t in sorted(measured) if t in truth]


def score(frames):
    """Frames valid, objects, gross errors, median px and distance errors."""
    errors, distance_errors, gross, n_objects = [], [], 0, 0
    for m, figures in frames:
        for o in m["objects"]:
            f = min(figures, key=lambda f: abs(f["disparity"] - o["disparity"]))
            e = abs(o["disparity"] - f["disparity"])
            n_objects += 1
            if e > GROSS_PX:
                gross += 1
                continue
            errors.append(e)
            distance_errors.append(abs(o["distance"] - f["depth"]) / f["depth"])
    return {
        "frames": len(frames),
        "valid": sum(m["valid"] for m, _ in frames),
        "objects": n_objects,
        "gross": gross,
        "median": statistics.median(errors) if errors else math.inf,
        "distance": (statistics.median(distance_errors) if distance_errors
                     else math.inf),
    }


def check(condition, message):
    print(("ok: " if condition else "FAILED: ") + message, flush=True)
    return condition


def check_moving(label, codec, scenarios=("two", "walk", "sideways"),
                 **views):
    good = True
    for scenario in scenarios:
        s = score(run(pipeline(scenario, 150, codec, **views)))
        name = f"{label} {scenario}"
        good &= check(s["valid"] >= 0.85 * s["frames"],
                      f"{name}: {s['valid']} of {s['frames']} frames valid")
        # The first figure: pairs that are not there.  What is left of them
        # is mispairing between figures split differently in the two views.
        good &= check(s["gross"] <= 0.04 * s["objects"],
                      f"{name}: {s['gross']} of {s['objects']} objects off by "
                      f"more than {GROSS_PX:.0f} px (<= 4 %)")
        good &= check(s["median"] <= 0.5,
                      f"{name}: median |disparity error| {s['median']:.3f} px")
        good &= check(s["distance"] <= 0.05,
                      f"{name}: median distance error "
                      f"{100 * s['distance']:.1f} %")
    return good


def check_still(label, codec, frames=1000):
    # A figure standing still at 2 m: whatever is reported is false.
    s = score(run(pipeline("still", frames, codec, "distance=2")))
    return check(s["valid"] == 0 and s["objects"] == 0,
                 f"{label} still: {s['valid']} valid frames and "
                 f"{s['objects']} valid objects in {s['frames']} frames")


def mjpeg():
    good = True
    for quality in (50, 75, 90):
        good &= check_moving(f"MJPEG q={quality}", codec_jpeg(quality))
    return good


def mjpeg_still():
    good = True
    for quality in (50, 75, 90):
        good &= check_still(f"MJPEG q={quality}", codec_jpeg(quality))
    return good


def mixed():
    # A colour MJPEG camera beside a grey raw one: reldisp reads the luma
    # of each as it comes.
    return check_moving(
        "colour MJPEG q=75 left, grey raw right", codec_jpeg(75),
        ("two", "sideways"), right_codec="",
        left_caps=CAPS.replace("GRAY8", "BGRx"))


def h264():
    good = check_moving("H.264 1 Mbit/s", codec_h264(1000))
    good &= check_still("H.264 1 Mbit/s", codec_h264(1000))
    return good


def outer_fifth(frames):
    """Distance errors of the objects whose box reaches the outer fifth."""
    errors = []
    for m, figures in frames:
        for o in m["objects"]:
            x0, _, x1, _ = o["box"]
            if x0 > 0.2 * WIDTH and x1 < 0.8 * WIDTH:
                continue
            f = min(figures, key=lambda f: abs(f["disparity"] - o["disparity"]))
            errors.append(abs(o["distance"] - f["depth"]) / f["depth"])
    return errors


def distortion():
    # The sideways walker reaches the outer fifth at each turn; raw video,
    # both cameras with the same barrel lens.
    src = "distortion=-0.2"
    without = outer_fifth(run(pipeline("sideways", 300, "", src)))
    corrected = outer_fifth(run(pipeline("sideways", 300, "", src, "k1=-0.2")))
    good = check(len(corrected) >= 30,
                 f"distortion: {len(corrected)} objects in the outer fifth")
    med_without = statistics.median(without) if without else math.inf
    med = statistics.median(corrected) if corrected else math.inf
    good &= check(med <= 0.03,
                  f"distortion: outer-fifth distance error {100 * med:.1f} % "
                  f"with k1 set (without: {100 * med_without:.1f} %)")
    good &= check(med_without > med,
                  "distortion: k1 makes the outer fifth more accurate")
    return good


def main():
    Gst.init(None)
    cases = {"mjpeg": mjpeg, "mjpeg-still": mjpeg_still, "mixed": mixed,
             "h264": h264, "distortion": distortion}
    if len(sys.argv) != 2 or sys.argv[1] not in cases:
        sys.exit(__doc__)
    sys.exit(0 if cases[sys.argv[1]]() else 1)


if __name__ == "__main__":
    main()
