// SPDX-License-Identifier: LGPL-2.1-or-later

#include "camera-motion.hpp"

#include "motion-kernels.hpp"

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
constexpr int kNoiseSampleTargetPixels = 1 << 13;

// Below this the two frames have the same brightness: no compensation, the
// difference stays exact.
constexpr double kNegligibleGainChange = 0.002;

// Darker pixels are too coarsely quantised to measure a gain on.
constexpr int kGainMinimumLevel = 32;

// A global change of brightness larger than this (a fraction) is an
// auto-exposure jump: compensating it is not exact (clipping, gamma), so the
// frame is flagged and not measured.  Smaller changes (flicker, slow
// exposure drift) are compensated.
constexpr double kBrightnessJump = 0.04;

// What compensation leaves over (the median signed difference, grey levels)
// beyond this is a change that is not a gain either: flagged too.
constexpr double kBrightnessChangeLevel = 1.5;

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

namespace {

// Samples a Gaussian within 2 sigma and quantises it to integer weights with
// the given sum; the centre takes the rounding so the kernel stays symmetric
// and sums exactly, which keeps half-plateau crossings unbiased.
std::vector<uint16_t> quantised_gaussian(double sigma, int radius, int sum) {
  std::vector<double> g(2 * radius + 1);
  double total = 0.0;
  for (int k = -radius; k <= radius; k++)
    total += g[k + radius] =
        sigma > 0.0 ? std::exp(-0.5 * k * k / (sigma * sigma)) : 1.0;
  std::vector<uint16_t> w(g.size());
  int outer = 0;
  for (int k = 1; k <= radius; k++) {
    const int v = static_cast<int>(std::lround(g[radius + k] / total * sum));
    w[radius + k] = w[radius - k] = static_cast<uint16_t>(v);
    outer += 2 * v;
  }
  w[radius] = static_cast<uint16_t>(sum - outer);
  return w;
}

}  // namespace

int filter_radius(double sigma) {
  return sigma > 0.0 ? static_cast<int>(std::ceil(2.0 * sigma)) : 0;
}

std::vector<uint16_t> filter_weights(double sigma, int sum) {
  return quantised_gaussian(sigma, filter_radius(sigma), sum);
}

void CameraMotion::prepare_kernel(double sigma) {
  if (sigma == kernel_sigma_) return;
  kernel_sigma_ = sigma;
  radius_ = filter_radius(sigma);
  kernel_h_ = filter_weights(sigma, kHorizontalWeightSum);
  kernel_v_ = filter_weights(sigma, kVerticalWeightSum);
  double eh = 0.0, ev = 0.0;
  for (uint16_t w : kernel_h_) eh += (w / 256.0) * (w / 256.0);
  for (uint16_t w : kernel_v_) ev += (w / 64.0) * (w / 64.0);
  kernel_energy_ = eh * ev;
}

namespace {

// Interpolated median of a histogram of integer levels first..first+n-1:
// level k stands for [k - 0.5, k + 0.5) (level 0 for [0, 0.5) when it is
// the lowest level of a histogram of magnitudes).
double histogram_median(const uint32_t *histogram, int n, int first,
                        uint32_t samples, bool magnitudes) {
  const double half = samples * 0.5;
  double cumulative = 0.0;
  for (int i = 0; i < n; i++) {
    const double next = cumulative + histogram[i];
    if (next >= half && histogram[i] > 0) {
      const int k = first + i;
      const bool zero_bin = magnitudes && k == 0;
      const double low = zero_bin ? 0.0 : k - 0.5;
      const double width = zero_bin ? 0.5 : 1.0;
      return low + width * (half - cumulative) / histogram[i];
    }
    cumulative = next;
  }
  return 0.0;
}

}  // namespace

CameraMotion::NoiseEstimate CameraMotion::estimate_noise(
    const ReldispPlane &frame) const {
  const int64_t pixels = static_cast<int64_t>(width_) * height_;
  const int step = static_cast<int>(
      std::clamp<int64_t>(pixels / kNoiseSampleTargetPixels, 1, height_));

  // The global gain between the frames (auto-exposure, flicker): the median
  // ratio of the pixels bright enough to show it.  Moving pixels are a
  // minority of those and barely move the median; where too few pixels are
  // bright (a dark scene), the gain is taken as 1.
  constexpr int kRatioBins = 1024;  // ratios 0.5 .. 1.5 in 1/1024
  // 2^26 / level: the ratio by a multiplication instead of a division.
  static const std::array<uint32_t, 256> kReciprocal = [] {
    std::array<uint32_t, 256> r{};
    for (int v = 1; v < 256; v++) r[v] = ((1u << 26) + v / 2) / v;
    return r;
  }();
  std::array<uint32_t, kRatioBins> ratios{};
  uint32_t bright = 0, sampled = 0;
  for (int y = 0; y < height_; y += 2 * step) {
    const uint8_t *a = frame.data + static_cast<ptrdiff_t>(y) * frame.stride;
    const uint8_t *b = reference_.data() + static_cast<size_t>(y) * width_;
    for (int x = 0; x < width_; x++) {
      sampled++;
      if (b[x] < kGainMinimumLevel || b[x] > 250 || a[x] > 250) continue;
      const int bin =
          static_cast<int>((a[x] * kReciprocal[b[x]] + (1u << 15)) >> 16) -
          512;
      ratios[std::clamp(bin, 0, kRatioBins - 1)]++;
      bright++;
    }
  }
  NoiseEstimate e;
  e.gain = 1.0;
  if (bright >= sampled / 2) {
    // A histogram of whole bins: level k stands for [k - 0.5, k + 0.5).
    e.gain = 0.5 + (histogram_median(ratios.data(), kRatioBins, 0, bright,
                                     false)) / 1024.0;
  }
  if (std::fabs(e.gain - 1.0) < kNegligibleGainChange) e.gain = 1.0;
  e.gain_q8 = static_cast<uint16_t>(
      std::clamp(std::lround(e.gain * 256.0), 1L, 4096L));

  // Robust estimates on the gain-compensated difference: the median of its
  // magnitude gives the noise, the median of its sign what compensation
  // left over.  Moving pixels are a minority and barely move either.
  std::array<uint32_t, 511> signed_levels{};
  uint32_t samples = 0;
  for (int y = 0; y < height_; y += step) {
    const uint8_t *a = frame.data + static_cast<ptrdiff_t>(y) * frame.stride;
    const uint8_t *b = reference_.data() + static_cast<size_t>(y) * width_;
    if (e.gain_q8 == 256) {
      for (int x = 0; x < width_; x++) signed_levels[a[x] - b[x] + 255]++;
    } else {
      for (int x = 0; x < width_; x++)
        signed_levels[a[x] - kernels::scaled(b[x], e.gain_q8) + 255]++;
    }
    samples += width_;
  }
  std::array<uint32_t, 256> magnitudes{};
  magnitudes[0] = signed_levels[255];
  for (int k = 1; k < 256; k++)
    magnitudes[k] = signed_levels[255 + k] + signed_levels[255 - k];
  e.sigma = histogram_median(magnitudes.data(), 256, 0, samples, true) /
            kHalfNormalMedian;
  e.shift = histogram_median(signed_levels.data(), 511, -255, samples, false);
  return e;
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
  raw_ring_.resize(static_cast<size_t>(taps) * w);
  ring_.resize(static_cast<size_t>(taps) * w);
  filtered_row_.resize(w);
  column_count16_.assign(w, 0);
  column_mass32_.assign(w, 0);
  row_count_.assign(h, 0);
  row_mass_.assign(h, 0.0f);

  // Before the pass below overwrites the reference.
  const NoiseEstimate noise = estimate_noise(frame);
  const double noise_sigma = noise.sigma;
  const double threshold =
      settings.threshold > 0
          ? settings.threshold
          : automatic_threshold(noise_sigma, settings.noise_factor);
  // The filtered difference is in 1/256 grey levels; a pixel's own
  // difference (whole grey levels) passes when it is above the threshold.
  const uint16_t threshold_q8 = static_cast<uint16_t>(
      std::min(65280L, std::lround(threshold * 256.0)));
  const uint8_t raw_minimum =
      static_cast<uint8_t>(std::min(255, threshold_q8 / 256 + 1));

  uint8_t *padded = padded_row_.data();
  int next_row = 0;
  uint32_t moving = 0;
  for (int y = 0; y < h; y++) {
    const int needed = std::min(y + r, h - 1);
    for (; next_row <= needed; next_row++) {
      const size_t slot = static_cast<size_t>(next_row % taps) * w;
      uint8_t *ref = reference_.data() + static_cast<size_t>(next_row) * w;
      const uint8_t *cur =
          frame.data + static_cast<ptrdiff_t>(next_row) * frame.stride;
      // The difference, and the current row becomes the next reference:
      // one pass, no separate copy of the frame.
      kernels::difference_and_store(cur, ref, noise.gain_q8, padded + r, w);
      std::memcpy(raw_ring_.data() + slot, padded + r, w);
      for (int i = 0; i < r; i++) {
        padded[i] = padded[r];
        padded[w + r + i] = padded[w + r - 1];
      }
      kernels::filter_row(padded, kernel_h_.data(), taps, w,
                          ring_.data() + slot);
    }

    const uint16_t *rows[kMaxTaps];
    for (int k = -r; k <= r; k++) {
      const int j = std::clamp(y + k, 0, h - 1);
      rows[k + r] = ring_.data() + static_cast<size_t>(j % taps) * w;
    }
    kernels::filter_column(rows, kernel_v_.data(), taps, w,
                           filtered_row_.data());

    const uint8_t *raw = raw_ring_.data() + static_cast<size_t>(y % taps) * w;
    uint8_t *mask_row =
        mask ? mask + static_cast<ptrdiff_t>(y) * mask_stride : nullptr;
    uint32_t row_mass = 0;
    const int row_count = kernels::threshold_and_project(
        filtered_row_.data(), raw, w, threshold_q8, raw_minimum,
        column_count16_.data(), column_mass32_.data(), &row_mass, mask_row);
    row_count_[y] = row_count;
    row_mass_[y] = static_cast<float>(row_mass);
    moving += static_cast<uint32_t>(row_count);
  }
  // The reference is the frame just analysed now.
  have_reference_ = true;

  column_count_.resize(w);
  column_mass_.resize(w);
  for (int x = 0; x < w; x++) {
    column_count_[x] = column_count16_[x];
    column_mass_[x] = static_cast<float>(column_mass32_[x]);
  }
  int32_t *column_count = column_count_.data();
  float *column_mass = column_mass_.data();

  std::memset(&out, 0, sizeof(out));
  out.threshold = threshold;
  out.noise_sigma = noise_sigma;
  out.brightness_gain = noise.gain;
  out.brightness_shift = noise.shift;
  // An exposure jump moves every pixel: the whole frame "moves", so no
  // extremity in it means anything.
  out.brightness_change = std::fabs(noise.gain - 1.0) > kBrightnessJump ||
                          std::fabs(noise.shift) >= kBrightnessChangeLevel;
  out.moving_pixels = moving;

  const int search_radius = r + 2;
  int first_column, last_column, first_row, last_row;
  double x0, x1, y0, y1;
  const bool columns =
      profile_extremities(column_count, column_mass, w, settings.min_pixels,
                          search_radius, first_column, last_column, x0, x1);
  if (!columns) return;
  // Motion only a column or two wide (a slow edge moving less than a pixel)
  // puts fewer than min_pixels in any row: a row then needs a moving pixel
  // in as many columns as move.
  int moving_columns = 0;
  for (int x = 0; x < w; x++)
    moving_columns += column_count[x] >= settings.min_pixels;
  const int row_minimum = std::max(1, std::min(settings.min_pixels,
                                               moving_columns));
  const bool rows = profile_extremities(row_count_.data(), row_mass_.data(), h,
                                        row_minimum, search_radius, first_row,
                                        last_row, y0, y1);
  if (!rows) return;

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
