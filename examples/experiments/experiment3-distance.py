#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Experiment 3 (stand): mean disparity of 80 frames at 1.0 to 5.0 m in 0.2 m
steps with an 8 cm baseline, against the ideal f·B/Z (the paper's
Figure 6)."""

import statistics

from common import BASELINE, FOCAL, output_path, pyplot, run_scenario


def main():
    distances = [round(1.0 + 0.2 * i, 1) for i in range(21)]
    table = []
    for z in distances:
        rows = run_scenario("stand", 80, f"distance={z}")
        valid = [r["disparity"] for r in rows if r["valid"]]
        ideal = FOCAL * BASELINE / z
        mean = statistics.fmean(valid) if valid else float("nan")
        sd = statistics.pstdev(valid) if len(valid) > 1 else float("nan")
        z_measured = FOCAL * BASELINE / mean if valid else float("nan")
        table.append((z, len(valid), len(rows), mean, sd, ideal, z_measured))

    plt = pyplot()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    zs = [row[0] for row in table]
    ax1.errorbar(zs, [row[3] for row in table], yerr=[row[4] for row in table],
                 fmt="o", ms=4, label="measured mean (±1 sd)")
    fine = [1.0 + 0.01 * i for i in range(401)]
    ax1.plot(fine, [FOCAL * BASELINE / z for z in fine], color="0.5",
             label="ideal f·B/Z")
    ax1.set_xlabel("distance (m)")
    ax1.set_ylabel("relative disparity (px)")
    ax1.legend()
    ax1.set_title("Experiment 3: disparity against distance")
    ax2.plot(zs, [row[3] - row[5] for row in table], "o-", ms=4)
    ax2.axhline(0, color="0.6")
    ax2.set_xlabel("distance (m)")
    ax2.set_ylabel("measured - ideal (px)")
    ax2.set_title("error")
    fig.tight_layout()
    fig.savefig(output_path("experiment3-distance.png"), dpi=100)

    print("| distance (m) | valid frames | mean disparity (px) | sd (px) | "
          "ideal f·B/Z (px) | error (px) | distance from mean (m) |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for z, n, total, mean, sd, ideal, zm in table:
        print(f"| {z:.1f} | {n}/{total} | {mean:.2f} | {sd:.2f} | {ideal:.2f} "
              f"| {mean - ideal:+.2f} | {zm:.3f} |")


if __name__ == "__main__":
    main()
