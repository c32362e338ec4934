// SPDX-License-Identifier: LGPL-2.1-or-later
//
// One moving region measured at full resolution: the frame difference in
// its box filtered, thresholded and projected onto columns and rows (only
// in bands along the edges of a large box), and the sub-pixel extremities
// of those profiles.

#pragma once

#include <cstdint>
#include <vector>

#include "block-grid.hpp"
#include "frame-pair.hpp"
#include "motion-kernels.hpp"
#include "reldisp-core.h"

namespace reldisp {

struct MotionSettings {
  double blur_sigma;
  int threshold;  // 0 = automatic
  double noise_factor;
  int min_pixels;
  int border_margin;
  int min_area;        // moving pixels a region needs to be reported
  int merge_distance;  // px: regions closer than this are one region
  bool single_region;  // all motion is one region (the paper's method)
};

// Regions at least this wide and tall are filtered at full resolution only
// in bands of kBandWidth along their edges (deeper when the extremity lies
// further in).
constexpr int kBandedMinimum = 96;
constexpr int kBandWidth = 16;

// The filter's radius and its weights quantised to the given sum.
int filter_radius(double sigma);
std::vector<uint16_t> filter_weights(double sigma, int sum);

// The separable Gaussian in fixed point: horizontal weights sum to 256, the
// vertical ones to 64, so every intermediate fits 16 bits and the filtered
// difference comes out in 1/256 grey levels.
struct MotionFilter {
  double sigma = -1.0;
  int radius = 0;
  std::vector<uint16_t> weights_h;
  std::vector<uint16_t> weights_v;
  double energy = 1.0;  // sum of squared 2D weights (as fractions)
  void prepare(double new_sigma);
};

// Sub-pixel extremities of a profile.  count[i] is the number of moving pixels
// in column (row) i, mass[i] the sum of their filtered differences.  Returns
// false when no entry reaches min_pixels.  first/last are the integer
// extremities, lo/hi the refined edges in [i, i + 1) coordinates.
bool profile_extremities(const int32_t *count, const float *mass, int n,
                         int min_pixels, int search_radius, int &first,
                         int &last, double &lo, double &hi);

struct Thresholds {
  uint16_t filtered_q8;  // on the filtered difference, 1/256 grey levels
  uint8_t raw_minimum;   // on the pixel's own difference, grey levels
};

// A component's box in pixels; shared when another component's box
// overlaps it, so that pixels must be told apart by their block's label.
struct PixelBox {
  int x0, y0, x1, y1;
  bool shared;
};

// What measuring a region reads.
struct ProfileInput {
  FramePair pair;
  const MotionFilter *filter;
  uint16_t gain_q8;  // the reference's brightness brought to the frame's
  Thresholds thresholds;
  const BlockGrid *grid;
  // The grid's block labels (BlockGrid::label_blocks()); read only in
  // shared boxes.
  const uint16_t *block_labels;
};

class RegionProfiler {
 public:
  // Measures component label in box: its moving pixels, sub-pixel box and
  // borders go to region.  False when it moves too little to be a region
  // (min_area, min_pixels).  mask, when not null, receives 255 for its
  // moving pixels.
  bool measure(const ProfileInput &in, const PixelBox &box, int label,
               const MotionSettings &settings, uint8_t *mask, int mask_stride,
               ReldispRegion &region);

 private:
  // Columns [x0, x1) and rows [y0, y1) of the frame.
  struct Span {
    int x0, x1, y0, y1;
  };
  // Where a projection adds up: column sums indexed from span.x0, row sums
  // from span.y0 (row_count and row_mass may be null).
  struct Sums {
    uint16_t *column_count;
    uint32_t *column_mass;
    int32_t *row_count;
    float *row_mass;
  };

  // Filters, thresholds and projects span of a component's box; returns the
  // moving pixels.
  uint32_t project_box(const ProfileInput &in, const PixelBox &box, int label,
                       const Span &span, const Sums &sums, uint8_t *mask,
                       int mask_stride);
  // The same for a large box, only in bands along its four edges, as deep
  // as its extremities need; returns the moving pixels as estimated from
  // the coarse pass.
  uint32_t project_bands(const ProfileInput &in, const PixelBox &box, int label,
                         const MotionSettings &settings);

  const kernels::Table &kernels_ = kernels::best_kernels();
  // Scratch reused across frames so the hot path does not allocate.
  std::vector<uint8_t> raw_ring_;  // (2r + 1) padded rows of |difference|
  std::vector<uint16_t> ring_;     // (2r + 1) horizontally filtered rows
  std::vector<uint16_t> filtered_row_;
  std::vector<uint8_t> mask_row_;
  std::vector<uint16_t> column_count16_;
  std::vector<uint16_t> band_count16_;  // column sums of the row bands
  std::vector<uint32_t> band_mass32_;
  std::vector<uint32_t> band_row_mass32_;
  std::vector<uint32_t> column_mass32_;
  std::vector<int32_t> column_count_;
  std::vector<float> column_mass_;
  std::vector<int32_t> row_count_;
  std::vector<float> row_mass_;
};

}  // namespace reldisp
