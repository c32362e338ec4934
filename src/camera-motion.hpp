// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Per-camera motion extremities: |Y(t) - Y(t-1)|, Gaussian filter, threshold,
// and the sub-pixel box of the moving columns and rows, in one pass over the
// frame with no full-frame intermediate image.

#pragma once

#include <cstdint>
#include <vector>

#include "reldisp-core.h"

namespace reldisp {

struct MotionSettings {
  double blur_sigma;
  int threshold;  // 0 = automatic
  double noise_factor;
  int min_pixels;
  int border_margin;
};

class CameraMotion {
 public:
  void reset();
  bool has_reference() const { return have_reference_; }
  int width() const { return width_; }
  int height() const { return height_; }

  // Throws std::bad_alloc; the frame was validated by the caller.
  void store_reference(const ReldispPlane &frame);

  // Differences frame against the stored reference (same size), fills out,
  // and makes frame the new reference.  mask, when not null, receives 255
  // for moving pixels and 0 elsewhere.
  void analyse(const ReldispPlane &frame, const MotionSettings &settings,
               ReldispCameraMotion &out, uint8_t *mask, int mask_stride);

 private:
  void prepare_kernel(double sigma);
  struct NoiseEstimate {
    double gain;       // current / reference brightness
    uint16_t gain_q8;  // the same in 1/256
    double sigma;      // of the compensated difference, grey levels
    double shift;      // its median signed value, grey levels
  };
  NoiseEstimate estimate_noise(const ReldispPlane &frame) const;
  double automatic_threshold(double noise_sigma, double noise_factor) const;

  bool have_reference_ = false;
  int width_ = 0;
  int height_ = 0;
  std::vector<uint8_t> reference_;

  // The separable filter in fixed point: horizontal weights sum to 256, the
  // vertical ones to 64, so every intermediate fits 16 bits and the filtered
  // difference comes out in 1/256 grey levels.
  double kernel_sigma_ = -1.0;
  int radius_ = 0;
  std::vector<uint16_t> kernel_h_;
  std::vector<uint16_t> kernel_v_;
  double kernel_energy_ = 1.0;  // sum of squared 2D weights (as fractions)

  // Scratch reused across frames so the hot path does not allocate.
  std::vector<uint8_t> padded_row_;
  std::vector<uint8_t> raw_ring_;      // (2r + 1) rows of |difference|
  std::vector<uint16_t> ring_;         // (2r + 1) horizontally filtered rows
  std::vector<uint16_t> filtered_row_;
  std::vector<uint16_t> column_count16_;
  std::vector<uint32_t> column_mass32_;
  std::vector<int32_t> column_count_;
  std::vector<float> column_mass_;
  std::vector<int32_t> row_count_;
  std::vector<float> row_mass_;
};

// Sub-pixel extremities of a profile.  count[i] is the number of moving pixels
// in column (row) i, mass[i] the sum of their filtered differences.  Returns
// false when no entry reaches min_pixels.  first/last are the integer
// extremities, lo/hi the refined edges in [i, i + 1) coordinates.
// The filter's radius and its weights quantised to the given sum.
int filter_radius(double sigma);
std::vector<uint16_t> filter_weights(double sigma, int sum);

bool profile_extremities(const int32_t *count, const float *mass, int n,
                         int min_pixels, int search_radius, int &first,
                         int &last, double &lo, double &hi);

}  // namespace reldisp
