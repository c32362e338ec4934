// SPDX-License-Identifier: LGPL-2.1-or-later

#include "noise-estimate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "block-grid.hpp"
#include "motion-kernels.hpp"

namespace reldisp {

namespace {

// Phi^-1(0.75): median(|N(0, s^2)|) = s times it, and so is a normal
// variable's upper quartile above its median.
constexpr double kHalfNormalMedian = 0.6744897502;

// Enough rows for a stable median at any frame size, few enough to cost a
// small fraction of the main pass.
constexpr int kNoiseSampleTargetPixels = 1 << 11;

// Below this the two frames have the same brightness: no compensation, the
// difference stays exact.
constexpr double kNegligibleGainChange = 0.002;

// Darker pixels are too coarsely quantised to measure a gain on.
constexpr int kGainMinimumLevel = 32;

// The interpolated level below which fraction of a histogram's samples
// lie; its levels are first..first+n-1, level k standing for [k - 0.5,
// k + 0.5) (level 0 for [0, 0.5) when it is the lowest level of a histogram
// of magnitudes).
double histogram_quantile(const uint32_t *histogram, int n, int first,
                          uint64_t samples, double fraction, bool magnitudes) {
  const double target = samples * fraction;
  // Counted in integers: a sum in double would make each bin wait for the
  // one before it.
  uint64_t cumulative = 0;
  for (int i = 0; i < n; i++) {
    const uint64_t next = cumulative + histogram[i];
    if (static_cast<double>(next) >= target && histogram[i] > 0) {
      const int k = first + i;
      const bool zero_bin = magnitudes && k == 0;
      const double low = zero_bin ? 0.0 : k - 0.5;
      const double width = zero_bin ? 0.5 : 1.0;
      return low +
             width * (target - static_cast<double>(cumulative)) / histogram[i];
    }
    cumulative = next;
  }
  return 0.0;
}

// Enough blocks for the quartiles of their means to be stable, few enough
// to read a small fraction of the frame.
constexpr int kBlockSampleTarget = 2048;

// Block sums of |difference| are counted up to this (a mean of 128 levels);
// anything above is motion, not noise.
constexpr int kBlockSumBins = 2048;

// The first, untrimmed pass over the blocks takes the spread from the 75th
// percentile, which moving blocks up to a quarter of the sample barely move;
// blocks more than this many such deviations above the median are then left
// out as moving.
constexpr double kMovingBlockDeviations = 6.0;

// Rows between the sampled ones.
int noise_sample_step(int width, int height) {
  const int64_t pixels = static_cast<int64_t>(width) * height;
  return static_cast<int>(
      std::clamp<int64_t>(pixels / kNoiseSampleTargetPixels, 1, height));
}

// The deviation of the still blocks' mean |difference| from its median
// and upper quartile, from bands of whole 4x4 blocks spread over the frame.
void estimate_block_noise(const FramePair &pair, uint16_t gain_q8,
                          NoiseEstimate &e) {
  const int blocks_x = pair.width / kBlockSize;
  const int blocks_y = pair.height / kBlockSize;
  e.block_deviation = 0.0;
  if (blocks_x < 1 || blocks_y < 1) return;
  const int bands = std::clamp(kBlockSampleTarget / blocks_x, 1, blocks_y);
  std::array<uint32_t, kBlockSumBins> sums{};
  for (int k = 0; k < bands; k++) {
    const int y0 = static_cast<int>((k + 0.5) * blocks_y / bands) * kBlockSize;
    const uint8_t *a[kBlockSize], *b[kBlockSize];
    for (int dy = 0; dy < kBlockSize; dy++) {
      a[dy] = pair.cur_row(y0 + dy);
      b[dy] = pair.ref_row(y0 + dy);
    }
    // A chunk of columns at a time: the column sums of |difference| over
    // the band's rows (a loop the compiler vectorises), then the blocks'.
    constexpr int kChunk = 256;
    static_assert(kChunk % kBlockSize == 0, "chunks hold whole blocks");
    uint16_t columns[kChunk];
    const int used = blocks_x * kBlockSize;
    for (int x0 = 0; x0 < used; x0 += kChunk) {
      const int n = std::min(kChunk, used - x0);
      for (int x = 0; x < n; x++) columns[x] = 0;
      for (int dy = 0; dy < kBlockSize; dy++) {
        const uint8_t *cur = a[dy] + x0, *ref = b[dy] + x0;
        if (gain_q8 == 256) {
          for (int x = 0; x < n; x++)
            columns[x] = static_cast<uint16_t>(
                columns[x] + std::abs(cur[x] - static_cast<int>(ref[x])));
        } else {
          for (int x = 0; x < n; x++)
            columns[x] = static_cast<uint16_t>(
                columns[x] +
                std::abs(cur[x] - kernels::scaled(ref[x], gain_q8)));
        }
      }
      for (int x = 0; x < n; x += kBlockSize) {
        const int sum =
            columns[x] + columns[x + 1] + columns[x + 2] + columns[x + 3];
        sums[std::min(sum, kBlockSumBins - 1)]++;
      }
    }
  }
  const uint64_t sampled = static_cast<uint64_t>(bands) * blocks_x;
  const double median =
      histogram_quantile(sums.data(), kBlockSumBins, 0, sampled, 0.5, false);
  const double quartile =
      histogram_quantile(sums.data(), kBlockSumBins, 0, sampled, 0.75, false);
  const double cutoff =
      median + kMovingBlockDeviations *
                   std::max(1.0, (quartile - median) / kHalfNormalMedian);
  // The still blocks only.
  const int still_bins =
      std::clamp(static_cast<int>(std::floor(cutoff)) + 1, 1, kBlockSumBins);
  uint64_t still = 0;
  for (int i = 0; i < still_bins; i++) still += sums[i];
  const double still_median =
      histogram_quantile(sums.data(), still_bins, 0, still, 0.5, false);
  const double still_quartile =
      histogram_quantile(sums.data(), still_bins, 0, still, 0.75, false);
  constexpr double kPixels = kBlockSize * kBlockSize;
  e.block_deviation = std::max(0.0, still_quartile - still_median) /
                      kHalfNormalMedian / kPixels;
}

}  // namespace

void prefetch_noise_samples(const FramePair &pair) {
  const int step = noise_sample_step(pair.width, pair.height);
  for (int y = 0; y < pair.height; y += step) {
    const uint8_t *a = pair.cur_row(y);
    const uint8_t *b = pair.ref_row(y);
    for (int x = 0; x < pair.width; x += 64) {
      __builtin_prefetch(a + x);
      __builtin_prefetch(b + x);
    }
  }
}

NoiseEstimate estimate_noise(const FramePair &pair) {
  const int width = pair.width, height = pair.height;
  const int step = noise_sample_step(pair.width, pair.height);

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
  auto usable = [](uint8_t level, uint8_t reference) {
    // & rather than &&: no branch in the counting loop below.
    return (reference >= kGainMinimumLevel) & (reference <= 250) &
           (level <= 250);
  };
  auto bin_value = [](uint8_t level, uint8_t reference) {
    return level * kReciprocal[reference] + (1u << 15);  // bin + 512 << 16
  };
  // Most frames keep their brightness.  Counting the ratios below and above
  // the bins that round to a gain of 1 (511-513, see below) settles that
  // without the histogram.
  uint32_t bright = 0, sampled = 0, below = 0, above = 0;
  uint64_t level_sum = 0;
  for (int y = 0; y < height; y += 2 * step) {
    const uint8_t *a = pair.cur_row(y);
    const uint8_t *b = pair.ref_row(y);
    for (int x = 0; x < width; x++) {
      level_sum += a[x];
      const uint32_t counted = usable(a[x], b[x]);
      const uint32_t v = bin_value(a[x], b[x]);
      bright += counted;
      below += counted & (v < (1023u << 16));   // bin <= 510
      above += counted & (v >= (1026u << 16));  // bin >= 514
    }
    sampled += width;
  }
  NoiseEstimate e;
  e.level = static_cast<double>(level_sum) / std::max<uint32_t>(sampled, 1);
  e.gain = 1.0;
  // The median bin is then 511, 512 or 513: a ratio within 1.5/1024 of 1,
  // inside kNegligibleGainChange.
  const bool unchanged = 2 * below < bright && 2 * above <= bright;
  if (bright >= sampled / 2 && !unchanged) {
    std::array<uint32_t, kRatioBins> ratios{};
    for (int y = 0; y < height; y += 2 * step) {
      const uint8_t *a = pair.cur_row(y);
      const uint8_t *b = pair.ref_row(y);
      for (int x = 0; x < width; x++) {
        if (!usable(a[x], b[x])) continue;
        const int bin = static_cast<int>(bin_value(a[x], b[x]) >> 16) - 512;
        ratios[std::clamp(bin, 0, kRatioBins - 1)]++;
      }
    }
    // A histogram of whole bins: level k stands for [k - 0.5, k + 0.5).
    e.gain = 0.5 + histogram_quantile(ratios.data(), kRatioBins, 0, bright, 0.5,
                                      false) /
                       1024.0;
  }
  if (std::fabs(e.gain - 1.0) < kNegligibleGainChange) e.gain = 1.0;
  e.gain_q8 =
      static_cast<uint16_t>(std::clamp(std::lround(e.gain * 256.0), 1L, 4096L));

  // Robust estimates on the gain-compensated difference: the median of its
  // magnitude gives the noise, the median of its sign what compensation
  // left over.  Moving pixels are a minority and barely move either.
  std::array<uint32_t, 511> signed_levels{};
  uint32_t samples = 0;
  for (int y = 0; y < height; y += step) {
    const uint8_t *a = pair.cur_row(y);
    const uint8_t *b = pair.ref_row(y);
    if (e.gain_q8 == 256) {
      for (int x = 0; x < width; x++) signed_levels[a[x] - b[x] + 255]++;
    } else {
      for (int x = 0; x < width; x++)
        signed_levels[a[x] - kernels::scaled(b[x], e.gain_q8) + 255]++;
    }
    samples += width;
  }
  std::array<uint32_t, 256> magnitudes{};
  magnitudes[0] = signed_levels[255];
  for (int k = 1; k < 256; k++)
    magnitudes[k] = signed_levels[255 + k] + signed_levels[255 - k];
  e.sigma = histogram_quantile(magnitudes.data(), 256, 0, samples, 0.5, true) /
            kHalfNormalMedian;
  e.shift =
      histogram_quantile(signed_levels.data(), 511, -255, samples, 0.5, false);
  estimate_block_noise(pair, e.gain_q8, e);
  return e;
}

}  // namespace reldisp
