#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Experiment 2 (rotate): a person at 1 m turning the shoulders: the left-most
and right-most disparities are two waves out of phase (the paper's
Figure 5)."""

import statistics

import numpy as np

from common import dominant_period, output_path, pyplot, run_scenario, demo


def main():
    # The whole figure's extremities, as in the paper: its two turning
    # shoulders would otherwise be measured as separate objects.
    rows = run_scenario("rotate", 480, reldisp_extra="separate-objects=false")
    both = [r for r in rows if r["leftmost_valid"] and r["rightmost_valid"]]
    t = np.array([r["time_s"] for r in both])
    left = np.array([r["leftmost_disparity"] for r in both])
    right = np.array([r["rightmost_disparity"] for r in both])
    r_measured = demo.pearson(list(left), list(right))
    r_truth = demo.pearson([r["true_leftmost_disparity"] for r in rows],
                           [r["true_rightmost_disparity"] for r in rows])
    # Phase of each wave at the turning frequency (0.25 Hz).
    w = 2 * np.pi * 0.25
    phase = lambda v: np.angle(np.sum((v - v.mean()) * np.exp(-1j * w * t)))
    difference = np.degrees(abs(np.angle(np.exp(1j * (phase(left) -
                                                      phase(right))))))
    period, _ = dominant_period(list(t), list(left))

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(t, left, ".-", ms=3, lw=0.6, label="left-most point")
    ax.plot(t, right, ".-", ms=3, lw=0.6, label="right-most point")
    ax.plot([r["time_s"] for r in rows],
            [r["true_leftmost_disparity"] for r in rows], color="tab:blue",
            alpha=0.3, lw=3, label="truth, left-most")
    ax.plot([r["time_s"] for r in rows],
            [r["true_rightmost_disparity"] for r in rows], color="tab:orange",
            alpha=0.3, lw=3, label="truth, right-most")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("relative disparity (px)")
    ax.set_title("Experiment 2: turning the shoulders at 1 m")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(output_path("experiment2-rotate.png"), dpi=100)

    print("| quantity | value |")
    print("| --- | --- |")
    print(f"| frames, with both pairs valid | {len(rows)}, {len(both)} |")
    print(f"| left-most vs right-most, Pearson r | {r_measured:.3f} "
          f"(truth {r_truth:.3f}) |")
    print(f"| phase difference at the turning frequency | {difference:.0f}° |")
    print(f"| period of the left-most wave | {period:.2f} s (turn period 4.00 s) |")
    print(f"| mean left-most, right-most disparity | {left.mean():.2f}, "
          f"{right.mean():.2f} px |")


if __name__ == "__main__":
    main()
