#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Experiment 1 (walk): the relative disparity of a person walking back and
forth between 0.7 m and 1.7 m is harmonic (the paper's Figure 4)."""

import math
import statistics

from common import dominant_period, output_path, pyplot, run_scenario, demo


def main():
    rows = run_scenario("walk", 600)
    valid = [r for r in rows if r["valid"]]
    t = [r["time_s"] for r in valid]
    d = [r["disparity"] for r in valid]
    period, peak = dominant_period(t, d)
    s = demo.summarise(rows)

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot([r["time_s"] for r in rows], [r["true_disparity"] for r in rows],
            color="0.6", lw=2, label="true disparity f·B/Z")
    ax.plot(t, d, ".", ms=3, label="measured relative disparity")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("relative disparity (px)")
    ax.set_title("Experiment 1: walking between 0.7 m and 1.7 m")
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(output_path("experiment1-walk.png"), dpi=100)

    print("| quantity | value |")
    print("| --- | --- |")
    print(f"| frames, valid | {s['frames']}, {s['valid']} |")
    print(f"| dominant period of the disparity (autocorrelation) | "
          f"{period:.2f} s (walk period 6.00 s), peak {peak:.2f} |")
    print(f"| disparity range | {min(d):.1f} – {max(d):.1f} px "
          f"(truth {min(r['true_disparity'] for r in rows):.1f} – "
          f"{max(r['true_disparity'] for r in rows):.1f}) |")
    print(f"| median abs. disparity error | {s['median_disparity_error']:.2f} px |")
    print(f"| distance vs truth, Pearson r | {s['distance_correlation']:.4f} |")
    print(f"| median distance error | {100 * s['median_distance_error']:.2f} % |")


if __name__ == "__main__":
    main()
