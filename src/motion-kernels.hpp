// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The per-row loops of the motion pass, written so that the compiler
// vectorises them (16-bit lanes); built for AVX2 and for the baseline, the
// better one chosen at run time (motion-kernels.cpp).  Each kernel's
// signature is the type named after it below; a Table holds one
// instruction set's kernels.

#pragma once

#include <cstddef>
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

// The coarse pass over one row of blocks (rows <= 4 rows of the frame):
// bit b % 64 of bits[b / 64] is set where the sum of d = |cur - ref * gain|
// over block b (columns 4b .. 4b + 3) is above limit, or above last_limit
// for a last block narrower than 4; the other bits of the row's words are
// cleared.  When copy is not null, each row of cur is also copied into it,
// at about the cost of the copy.  Returns whether any block moves.
using MovingBlocks = bool(const uint8_t *cur, ptrdiff_t cur_stride,
                          const uint8_t *ref, ptrdiff_t ref_stride,
                          uint8_t *copy, ptrdiff_t copy_stride, int rows,
                          uint16_t gain_q8, uint32_t limit, uint32_t last_limit,
                          uint64_t *bits, int width);

// diff[x] = |cur[x] - ref[x] * gain|.
using Difference = void(const uint8_t *cur, const uint8_t *ref,
                        uint16_t gain_q8, uint8_t *diff, int width);

// out[x] = (sum_k weights[k] * padded[x + k] + 32) >> 6: 1/4 grey levels.
using FilterRow = void(const uint8_t *padded, const uint16_t *weights, int taps,
                       int width, uint16_t *out);

// out[x] = sum_k weights[k] * rows[k][x]: 1/256 grey levels.
using FilterColumn = void(const uint16_t *const *rows, const uint16_t *weights,
                          int taps, int width, uint16_t *out);

// A pixel is above when filtered > threshold, moving when also
// raw >= raw_minimum.  Adds moving to column_count and above values to
// column_mass, writes the mask (255 moving) when not null, returns the
// row's moving count and stores its above mass.
using ThresholdAndProject = int(const uint16_t *filtered, const uint8_t *raw,
                                int width, uint16_t threshold,
                                uint8_t raw_minimum, uint16_t *column_count,
                                uint32_t *column_mass, uint32_t *row_mass,
                                uint8_t *mask);

// filter_column() and threshold_and_project() in one pass, without a mask
// and without the filtered row in memory (scratch, width entries, is used
// only for radii without a fixed-size version).
using FilterColumnAndProject = int(const uint16_t *const *rows,
                                   const uint16_t *weights, int taps,
                                   const uint8_t *raw, int width,
                                   uint16_t threshold, uint8_t raw_minimum,
                                   uint16_t *column_count,
                                   uint32_t *column_mass, uint32_t *row_mass,
                                   uint16_t *scratch);

// A strip of a frame's difference, filtered, thresholded and projected in
// one call: the bands along a region's edges are narrow, and row by row
// they would cost more in calls than in pixels.
constexpr int kStripWidth = 16;

struct StripInput {
  const uint8_t *cur;  // the frame
  ptrdiff_t cur_stride;
  const uint8_t *ref;  // the reference, the frame's size
  ptrdiff_t ref_stride;
  int width, height;
  uint16_t gain_q8;
  const uint16_t *weights_h;  // 2 * radius + 1 each, as filter_row() and
  const uint16_t *weights_v;  // filter_column() take them
  int radius;
  uint16_t threshold;
  uint8_t raw_minimum;
};

// Columns [x0, x0 + n) (n <= kStripWidth) and rows [y0, y1) of the filtered
// difference, with the frame's edge pixels repeated beyond it, exactly as
// difference(), filter_row(), filter_column() and threshold_and_project()
// would give them: moving pixels are added to column_count[0, n), above
// values to column_mass[0, n) and, when row_count is not null, to
// row_count[0, y1 - y0) and row_mass[0, y1 - y0).  Returns the moving
// pixels.
using ProjectStrip = uint32_t(const StripInput &in, int x0, int n, int y0,
                              int y1, uint16_t *column_count,
                              uint32_t *column_mass, int32_t *row_count,
                              uint32_t *row_mass);

// One instruction set's kernels; each is written once, in
// motion-kernels-impl.hpp, compiled once per instruction set.
struct Table {
  MovingBlocks *moving_blocks;
  Difference *difference;
  FilterRow *filter_row;
  FilterColumn *filter_column;
  ThresholdAndProject *threshold_and_project;
  FilterColumnAndProject *filter_column_and_project;
  ProjectStrip *project_strip;
};

// The kernels of the baseline instruction set.
const Table &baseline_kernels();
// The best kernels for this processor: AVX2 where it has it (x86-64
// builds), the baseline otherwise; chosen once.
const Table &best_kernels();

}  // namespace kernels
}  // namespace reldisp
