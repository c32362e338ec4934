// SPDX-License-Identifier: LGPL-2.1-or-later

#include "camera-motion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>

namespace reldisp {

namespace {

// Moments of |N(0, s^2)|: mean s * sqrt(2 / pi), deviation s * sqrt(1 - 2 /
// pi).
constexpr double kHalfNormalMean = 0.7978845608;
constexpr double kHalfNormalDeviation = 0.6028102749;
// median(|N(0, s^2)|) = s * Phi^-1(0.75).
constexpr double kHalfNormalMedian = 0.6744897502;

// Below this the automatic threshold would follow quantisation noise of
// clean or synthetic footage, where any change at all is real motion.
constexpr double kMinimumAutomaticThreshold = 4.0;

// Enough rows for a stable median at any frame size, few enough to cost a
// small fraction of the main pass.
constexpr int kNoiseSampleTargetPixels = 1 << 16;

double refine_low_edge(const float *mass, int first, int last, int radius) {
  const int end = std::min(first + radius, last);
  float plateau = 0.0f;
  for (int i = first; i <= end; i++) plateau = std::max(plateau, mass[i]);
  const float half = plateau * 0.5f;

  int i = first;
  if (mass[i] >= half) {
    while (i > 0 && mass[i - 1] >= half) i--;
  } else {
    while (i < end && mass[i] < half) i++;
  }
  if (i == 0) return 0.0;
  const double below = mass[i - 1];
  const double above = mass[i];
  // Pixel i's centre is at i + 0.5; the edge is where the profile crosses
  // half its plateau, which for a symmetric filter is the unblurred edge.
  return i - 0.5 + (half - below) / (above - below);
}

double refine_high_edge(const float *mass, int n, int first, int last,
                        int radius) {
  const int start = std::max(last - radius, first);
  float plateau = 0.0f;
  for (int i = start; i <= last; i++) plateau = std::max(plateau, mass[i]);
  const float half = plateau * 0.5f;

  int i = last;
  if (mass[i] >= half) {
    while (i < n - 1 && mass[i + 1] >= half) i++;
  } else {
    while (i > start && mass[i] < half) i--;
  }
  if (i == n - 1) return n;
  const double above = mass[i];
  const double below = mass[i + 1];
  return i + 0.5 + (above - half) / (above - below);
}

}  // namespace

bool profile_extremities(const int32_t *count, const float *mass, int n,
                         int min_pixels, int search_radius, int &first,
                         int &last, double &lo, double &hi) {
  first = -1;
  for (int i = 0; i < n; i++) {
    if (count[i] >= min_pixels) {
      first = i;
      break;
    }
  }
  if (first < 0) return false;
  last = first;
  for (int i = n - 1; i > first; i--) {
    if (count[i] >= min_pixels) {
      last = i;
      break;
    }
  }
  lo = refine_low_edge(mass, first, last, search_radius);
  hi = refine_high_edge(mass, n, first, last, search_radius);
  return true;
}

void CameraMotion::reset() {
  have_reference_ = false;
  width_ = 0;
  height_ = 0;
}

void CameraMotion::store_reference(const ReldispPlane &frame) {
  const size_t size = static_cast<size_t>(frame.width) * frame.height;
  if (reference_.size() != size) reference_.resize(size);
  for (int y = 0; y < frame.height; y++) {
    std::memcpy(reference_.data() + static_cast<size_t>(y) * frame.width,
                frame.data + static_cast<ptrdiff_t>(y) * frame.stride,
                frame.width);
  }
  width_ = frame.width;
  height_ = frame.height;
  have_reference_ = true;
}

void CameraMotion::prepare_kernel(double sigma) {
  if (sigma == kernel_sigma_) return;
  kernel_sigma_ = sigma;
  radius_ = sigma > 0.0 ? static_cast<int>(std::ceil(3.0 * sigma)) : 0;
  kernel_.assign(2 * radius_ + 1, 0.0f);
  if (radius_ == 0) {
    kernel_[0] = 1.0f;
  } else {
    double sum = 0.0;
    for (int k = -radius_; k <= radius_; k++) {
      const double w = std::exp(-0.5 * k * k / (sigma * sigma));
      kernel_[k + radius_] = static_cast<float>(w);
      sum += w;
    }
    for (float &w : kernel_) w = static_cast<float>(w / sum);
  }
  double energy_1d = 0.0;
  for (float w : kernel_) energy_1d += static_cast<double>(w) * w;
  kernel_energy_ = energy_1d * energy_1d;
}

double CameraMotion::estimate_noise_sigma(const ReldispPlane &frame) const {
  // A robust estimate: the median of |difference| over a subsample of rows.
  // Moving pixels are a minority of the frame and barely move the median.
  std::array<uint32_t, 256> histogram{};
  const int64_t pixels = static_cast<int64_t>(width_) * height_;
  const int step = static_cast<int>(
      std::clamp<int64_t>(pixels / kNoiseSampleTargetPixels, 1, height_));
  uint32_t samples = 0;
  for (int y = 0; y < height_; y += step) {
    const uint8_t *a = frame.data + static_cast<ptrdiff_t>(y) * frame.stride;
    const uint8_t *b = reference_.data() + static_cast<size_t>(y) * width_;
    for (int x = 0; x < width_; x++) histogram[std::abs(a[x] - b[x])]++;
    samples += width_;
  }
  // Interpolated median: integer level k stands for [k - 0.5, k + 0.5), and
  // level 0 for [0, 0.5).
  const double half = samples * 0.5;
  double cumulative = 0.0;
  for (int k = 0; k < 256; k++) {
    const double next = cumulative + histogram[k];
    if (next >= half && histogram[k] > 0) {
      const double low = k == 0 ? 0.0 : k - 0.5;
      const double width = k == 0 ? 0.5 : 1.0;
      const double median =
          low + width * (half - cumulative) / static_cast<double>(histogram[k]);
      return median / kHalfNormalMedian;
    }
    cumulative = next;
  }
  return 0.0;
}

double CameraMotion::automatic_threshold(double noise_sigma,
                                         double noise_factor) const {
  // The filter keeps the mean of |d| and shrinks its spread by the square
  // root of the kernel's energy (independent pixel noise).
  const double mean = kHalfNormalMean * noise_sigma;
  const double deviation =
      kHalfNormalDeviation * noise_sigma * std::sqrt(kernel_energy_);
  return std::max(kMinimumAutomaticThreshold, mean + noise_factor * deviation);
}

void CameraMotion::analyse(const ReldispPlane &frame,
                           const MotionSettings &settings,
                           ReldispCameraMotion &out, uint8_t *mask,
                           int mask_stride) {
  prepare_kernel(settings.blur_sigma);
  const int w = width_;
  const int h = height_;
  const int r = radius_;
  const int taps = 2 * r + 1;

  padded_row_.resize(static_cast<size_t>(w) + 2 * r);
  ring_.resize(static_cast<size_t>(taps) * w);
  filtered_row_.resize(w);
  column_count_.assign(w, 0);
  column_mass_.assign(w, 0.0f);
  row_count_.assign(h, 0);
  row_mass_.assign(h, 0.0f);

  const double noise_sigma = estimate_noise_sigma(frame);
  const double threshold =
      settings.threshold > 0
          ? settings.threshold
          : automatic_threshold(noise_sigma, settings.noise_factor);
  const float threshold_f = static_cast<float>(threshold);
  const float *kernel = kernel_.data();

  auto filter_row_horizontally = [&](int y, float *dst) {
    const uint8_t *a = frame.data + static_cast<ptrdiff_t>(y) * frame.stride;
    const uint8_t *b = reference_.data() + static_cast<size_t>(y) * w;
    float *padded = padded_row_.data();
    for (int x = 0; x < w; x++)
      padded[x + r] = static_cast<float>(std::abs(a[x] - b[x]));
    for (int i = 0; i < r; i++) {
      padded[i] = padded[r];
      padded[w + r + i] = padded[w + r - 1];
    }
    for (int x = 0; x < w; x++) {
      float sum = 0.0f;
      for (int k = 0; k < taps; k++) sum += kernel[k] * padded[x + k];
      dst[x] = sum;
    }
  };

  int next_row = 0;
  float *filtered = filtered_row_.data();
  int32_t *column_count = column_count_.data();
  float *column_mass = column_mass_.data();
  uint32_t moving = 0;
  for (int y = 0; y < h; y++) {
    const int needed = std::min(y + r, h - 1);
    for (; next_row <= needed; next_row++)
      filter_row_horizontally(
          next_row, ring_.data() + static_cast<size_t>(next_row % taps) * w);

    std::fill(filtered, filtered + w, 0.0f);
    for (int k = -r; k <= r; k++) {
      const int j = std::clamp(y + k, 0, h - 1);
      const float *src = ring_.data() + static_cast<size_t>(j % taps) * w;
      const float weight = kernel[k + r];
      for (int x = 0; x < w; x++) filtered[x] += weight * src[x];
    }

    // A pixel moves when its filtered difference passes the threshold and so
    // does its own: the filter suppresses noise, and the second test keeps
    // it from spreading one hot pixel over the rows and columns around it.
    // The crossings are refined on the filtered values alone, which keep the
    // edge's symmetric profile.
    const uint8_t *a = frame.data + static_cast<ptrdiff_t>(y) * frame.stride;
    const uint8_t *b = reference_.data() + static_cast<size_t>(y) * w;
    uint8_t *mask_row =
        mask ? mask + static_cast<ptrdiff_t>(y) * mask_stride : nullptr;
    int32_t row_count = 0;
    float row_mass = 0.0f;
    for (int x = 0; x < w; x++) {
      const float v = filtered[x];
      const bool above = v > threshold_f;
      const bool is_moving =
          above && static_cast<float>(std::abs(a[x] - b[x])) > threshold_f;
      const float kept = above ? v : 0.0f;
      column_count[x] += is_moving;
      column_mass[x] += kept;
      row_count += is_moving;
      row_mass += kept;
      if (mask_row) mask_row[x] = is_moving ? 255 : 0;
    }
    row_count_[y] = row_count;
    row_mass_[y] = row_mass;
    moving += static_cast<uint32_t>(row_count);
  }

  std::memset(&out, 0, sizeof(out));
  out.threshold = threshold;
  out.noise_sigma = noise_sigma;
  out.moving_pixels = moving;

  const int search_radius = r + 2;
  int first_column, last_column, first_row, last_row;
  double x0, x1, y0, y1;
  const bool columns =
      profile_extremities(column_count, column_mass, w, settings.min_pixels,
                          search_radius, first_column, last_column, x0, x1);
  const bool rows = profile_extremities(row_count_.data(), row_mass_.data(), h,
                                        settings.min_pixels, search_radius,
                                        first_row, last_row, y0, y1);
  if (!columns || !rows) return;

  const int margin = settings.border_margin;
  out.motion = 1;
  out.x0 = x0;
  out.x1 = x1;
  out.y0 = y0;
  out.y1 = y1;
  out.left_at_border = first_column <= margin;
  out.right_at_border = w - 1 - last_column <= margin;
  out.top_at_border = first_row <= margin;
  out.bottom_at_border = h - 1 - last_row <= margin;
}

}  // namespace reldisp
