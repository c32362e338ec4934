// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The per-row loops of the motion pass, written so that the compiler
// vectorises them (16-bit lanes); built for AVX2 and for the baseline, the
// better one chosen at run time (motion-kernels.cpp).

#pragma once

#include <cstdint>

namespace reldisp {

constexpr int kHorizontalWeightSum = 256;
constexpr int kVerticalWeightSum = 64;
// blur_sigma <= 20 gives radius <= 40.
constexpr int kMaxTaps = 81;

namespace kernels {

// A reference value brought to the current frame's brightness.
inline int scaled(uint8_t value, uint16_t gain_q8) {
  const int v = (value * gain_q8 + 128) >> 8;
  return v > 255 ? 255 : v;
}

// d = |cur[x] - ref[x] * gain| is added to sums[x / 4], and copy[x] =
// cur[x]: the coarse pass, at about the cost of copying the row.
void difference_copy_and_sum(const uint8_t *cur, const uint8_t *ref,
                             uint16_t gain_q8, uint8_t *copy, uint32_t *sums,
                             int width);

// diff[x] = |cur[x] - ref[x] * gain|.
void difference(const uint8_t *cur, const uint8_t *ref, uint16_t gain_q8,
                uint8_t *diff, int width);

// out[x] = (sum_k weights[k] * padded[x + k] + 32) >> 6: 1/4 grey levels.
void filter_row(const uint8_t *padded, const uint16_t *weights, int taps,
                int width, uint16_t *out);

// out[x] = sum_k weights[k] * rows[k][x]: 1/256 grey levels.
void filter_column(const uint16_t *const *rows, const uint16_t *weights,
                   int taps, int width, uint16_t *out);

// A pixel is above when filtered > threshold, moving when also
// raw >= raw_minimum.  Adds moving to column_count and above values to
// column_mass, writes the mask (255 moving) when not null, returns the
// row's moving count and stores its above mass.
int threshold_and_project(const uint16_t *filtered, const uint8_t *raw,
                          int width, uint16_t threshold, uint8_t raw_minimum,
                          uint16_t *column_count, uint32_t *column_mass,
                          uint32_t *row_mass, uint8_t *mask);

// filter_column() and threshold_and_project() in one pass, without a mask
// and without the filtered row in memory (scratch, width entries, is used
// only for radii without a fixed-size version).
int filter_column_and_project(const uint16_t *const *rows,
                              const uint16_t *weights, int taps,
                              const uint8_t *raw, int width, uint16_t threshold,
                              uint8_t raw_minimum, uint16_t *column_count,
                              uint32_t *column_mass, uint32_t *row_mass,
                              uint16_t *scratch);

}  // namespace kernels
}  // namespace reldisp
