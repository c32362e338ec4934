# SPDX-License-Identifier: LGPL-2.1-or-later
"""Shared by the experiment scripts: the demo's pipeline and helpers."""

import importlib.util
import os

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.normpath(os.path.join(HERE, "..", ".."))
_spec = importlib.util.spec_from_file_location(
    "reldisp_demo", os.path.join(TOP, "examples", "demo", "reldisp_demo.py"))
demo = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(demo)
Gst = demo.Gst

BASELINE = 0.08
HFOV = 60.0
WIDTH, HEIGHT = 640, 480
FOCAL = (WIDTH / 2) / __import__("math").tan(__import__("math").radians(HFOV / 2))


def run_scenario(scenario, frames, src_extra="", reldisp_extra=""):
    Gst.init(None)
    return demo.collect(demo.SYNTHETIC.format(
        scenario=scenario, frames=frames, width=WIDTH, height=HEIGHT,
        baseline=BASELINE, hfov=HFOV, src_extra=src_extra,
        reldisp_extra=reldisp_extra) + "fakesink")


def output_path(name):
    folder = os.environ.get("EXPERIMENTS_OUT", os.path.join(TOP, "docs", "img"))
    os.makedirs(folder, exist_ok=True)
    return os.path.join(folder, name)


def pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def dominant_period(times, values):
    """The lag (s) of the highest autocorrelation peak after the first dip."""
    import numpy as np
    v = np.asarray(values, dtype=float)
    v = v - v.mean()
    ac = np.correlate(v, v, mode="full")[len(v) - 1:]
    ac /= ac[0]
    dt = (times[-1] - times[0]) / (len(times) - 1)
    dip = int(np.argmax(ac < 0)) if np.any(ac < 0) else 1
    peak = dip + int(np.argmax(ac[dip:]))
    return peak * dt, float(ac[peak])
