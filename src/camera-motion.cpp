// SPDX-License-Identifier: LGPL-2.1-or-later

#include "camera-motion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>

#include "motion-kernels.hpp"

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
constexpr int kNoiseSampleTargetPixels = 1 << 11;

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

// The coarse pass: a block moves when its mean |difference| is this many of
// its own noise deviations above the noise mean (or above half the pixel
// threshold, whichever is higher): a block inside anything the pixel test
// would find passes, and a frame of noise gives about one block in 10^5.
constexpr double kBlockNoiseFactor = 5.0;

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
  reference_borrowed_ = false;
  reference_data_ = nullptr;
  width_ = 0;
  height_ = 0;
}

void CameraMotion::set_reference(const uint8_t *data, ptrdiff_t stride,
                                 bool borrowed) {
  reference_data_ = data;
  reference_stride_ = stride;
  reference_borrowed_ = borrowed;
  have_reference_ = true;
}

void CameraMotion::store_reference(const ReldispPlane &frame, bool borrow) {
  have_reference_ = false;  // until it is stored
  width_ = frame.width;
  height_ = frame.height;
  if (borrow) {
    set_reference(frame.data, frame.stride, true);
    return;
  }
  reference_.resize(static_cast<size_t>(frame.width) * frame.height);
  for (int y = 0; y < frame.height; y++) {
    std::memcpy(reference_.data() + static_cast<size_t>(y) * frame.width,
                frame.data + static_cast<ptrdiff_t>(y) * frame.stride,
                frame.width);
  }
  set_reference(reference_.data(), frame.width, false);
}

void CameraMotion::own_reference() {
  if (!have_reference_ || !reference_borrowed_) return;
  const ReldispPlane borrowed{reference_data_, width_, height_,
                              static_cast<int>(reference_stride_)};
  store_reference(borrowed, false);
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
  // Counted in integers: a sum in double would make each bin wait for the
  // one before it.
  uint64_t cumulative = 0;
  for (int i = 0; i < n; i++) {
    const uint64_t next = cumulative + histogram[i];
    if (2 * next >= samples && histogram[i] > 0) {
      const int k = first + i;
      const bool zero_bin = magnitudes && k == 0;
      const double low = zero_bin ? 0.0 : k - 0.5;
      const double width = zero_bin ? 0.5 : 1.0;
      return low + width * (samples * 0.5 - static_cast<double>(cumulative)) /
                       histogram[i];
    }
    cumulative = next;
  }
  return 0.0;
}

}  // namespace

int CameraMotion::noise_sample_step() const {
  const int64_t pixels = static_cast<int64_t>(width_) * height_;
  return static_cast<int>(
      std::clamp<int64_t>(pixels / kNoiseSampleTargetPixels, 1, height_));
}

void CameraMotion::prefetch_noise_samples(const ReldispPlane &frame) const {
  if (!have_reference_ || frame.width != width_ || frame.height != height_)
    return;
  const int step = noise_sample_step();
  for (int y = 0; y < height_; y += step) {
    const uint8_t *a = frame.data + static_cast<ptrdiff_t>(y) * frame.stride;
    const uint8_t *b = reference_data_ + y * reference_stride_;
    for (int x = 0; x < width_; x += 64) {
      __builtin_prefetch(a + x);
      __builtin_prefetch(b + x);
    }
  }
}

CameraMotion::NoiseEstimate CameraMotion::estimate_noise(
    const ReldispPlane &frame) const {
  const int step = noise_sample_step();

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
  for (int y = 0; y < height_; y += 2 * step) {
    const uint8_t *a = frame.data + static_cast<ptrdiff_t>(y) * frame.stride;
    const uint8_t *b = reference_data_ + y * reference_stride_;
    for (int x = 0; x < width_; x++) {
      const uint32_t counted = usable(a[x], b[x]);
      const uint32_t v = bin_value(a[x], b[x]);
      bright += counted;
      below += counted & (v < (1023u << 16));   // bin <= 510
      above += counted & (v >= (1026u << 16));  // bin >= 514
    }
    sampled += width_;
  }
  NoiseEstimate e;
  e.gain = 1.0;
  // The median bin is then 511, 512 or 513: a ratio within 1.5/1024 of 1,
  // inside kNegligibleGainChange.
  const bool unchanged = 2 * below < bright && 2 * above <= bright;
  if (bright >= sampled / 2 && !unchanged) {
    std::array<uint32_t, kRatioBins> ratios{};
    for (int y = 0; y < height_; y += 2 * step) {
      const uint8_t *a = frame.data + static_cast<ptrdiff_t>(y) * frame.stride;
      const uint8_t *b = reference_data_ + y * reference_stride_;
      for (int x = 0; x < width_; x++) {
        if (!usable(a[x], b[x])) continue;
        const int bin = static_cast<int>(bin_value(a[x], b[x]) >> 16) - 512;
        ratios[std::clamp(bin, 0, kRatioBins - 1)]++;
      }
    }
    // A histogram of whole bins: level k stands for [k - 0.5, k + 0.5).
    e.gain =
        0.5 + (histogram_median(ratios.data(), kRatioBins, 0, bright, false)) /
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
  for (int y = 0; y < height_; y += step) {
    const uint8_t *a = frame.data + static_cast<ptrdiff_t>(y) * frame.stride;
    const uint8_t *b = reference_data_ + y * reference_stride_;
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

void CameraMotion::coarse_pass(const ReldispPlane &frame, uint16_t gain_q8,
                               double block_threshold, bool copy) {
  const int w = width_, h = height_;
  if (copy) next_reference_.resize(static_cast<size_t>(w) * h);
  blocks_x_ = (w + kBlockSize - 1) / kBlockSize;
  blocks_y_ = (h + kBlockSize - 1) / kBlockSize;
  block_words_ = (blocks_x_ + 63) / 64;
  moving_bits_.resize(static_cast<size_t>(blocks_y_) * block_words_);
  row_moves_.resize(blocks_y_);
  const int last_columns = w % kBlockSize;
  for (int by = 0; by < blocks_y_; by++) {
    const int y = by * kBlockSize;
    const int rows = std::min(kBlockSize, h - y);
    row_moves_[by] = kernels::moving_blocks(
        frame.data + static_cast<ptrdiff_t>(y) * frame.stride, frame.stride,
        reference_data_ + y * reference_stride_, reference_stride_,
        copy ? next_reference_.data() + static_cast<size_t>(y) * w : nullptr, w,
        rows, gain_q8,
        static_cast<uint32_t>(block_threshold * rows * kBlockSize),
        static_cast<uint32_t>(block_threshold * rows * last_columns),
        moving_bits_.data() + static_cast<size_t>(by) * block_words_, w);
  }
}

void CameraMotion::Component::take_in(const Component &o) {
  x0 = std::min(x0, o.x0);
  y0 = std::min(y0, o.y0);
  x1 = std::max(x1, o.x1);
  y1 = std::max(y1, o.y1);
  active_x0 = std::min(active_x0, o.active_x0);
  active_y0 = std::min(active_y0, o.active_y0);
  active_x1 = std::max(active_x1, o.active_x1);
  active_y1 = std::max(active_y1, o.active_y1);
}

namespace {

// bits |= (bits << step) | (bits >> step) along a row of nw words, bit x of
// the row being bit x % 64 of word x / 64; scratch holds nw words.
void shift_or(uint64_t *bits, int nw, int step, uint64_t *scratch) {
  if (step < 64) {
    // In place: the word below is kept as it was before this pass.
    uint64_t below = 0;
    for (int i = 0; i < nw; i++) {
      const uint64_t word = bits[i];
      const uint64_t above = i + 1 < nw ? bits[i + 1] : 0;
      bits[i] = word | word << step | below >> (64 - step) | word >> step |
                above << (64 - step);
      below = word;
    }
    return;
  }
  for (int i = 0; i < nw; i++) scratch[i] = bits[i];
  const int words = step / 64, offset = step % 64;
  for (int i = 0; i < nw; i++) {
    uint64_t from_below = 0, from_above = 0;  // bits x - step, x + step
    const int lo = i - words, hi = i + words;
    if (lo >= 0) {
      from_below = scratch[lo] << offset;
      if (offset && lo > 0) from_below |= scratch[lo - 1] >> (64 - offset);
    }
    if (hi < nw) {
      from_above = scratch[hi] >> offset;
      if (offset && hi + 1 < nw) from_above |= scratch[hi + 1] << (64 - offset);
    }
    bits[i] |= from_below | from_above;
  }
}

// The first bit at or after from that is set (clear), or nw * 64.
int next_bit(const uint64_t *bits, int nw, int from, bool set) {
  int i = from / 64;
  if (i >= nw) return nw * 64;
  uint64_t word = (set ? bits[i] : ~bits[i]) & (~uint64_t{0} << (from % 64));
  while (!word) {
    if (++i == nw) return nw * 64;
    word = set ? bits[i] : ~bits[i];
  }
  return i * 64 + __builtin_ctzll(word);
}

// The last set bit before end, or -1.
int last_bit_before(const uint64_t *bits, int end) {
  if (end <= 0) return -1;
  int i = (end - 1) / 64;
  const int used = (end - 1) % 64 + 1;  // bits of word i below end
  uint64_t word =
      bits[i] & (used == 64 ? ~uint64_t{0} : (uint64_t{1} << used) - 1);
  while (!word) {
    if (--i < 0) return -1;
    word = bits[i];
  }
  return i * 64 + 63 - __builtin_clzll(word);
}

// Inline: without a popcnt instruction in the baseline build GCC calls a
// library function.
int popcount(uint64_t w) {
  w -= (w >> 1) & 0x5555555555555555u;
  w = (w & 0x3333333333333333u) + ((w >> 2) & 0x3333333333333333u);
  w = (w + (w >> 4)) & 0x0f0f0f0f0f0f0f0fu;
  return static_cast<int>((w * 0x0101010101010101u) >> 56);
}

// The set bits in [from, to).
int count_bits(const uint64_t *bits, int from, int to) {
  int count = 0;
  while (from < to) {
    const int i = from / 64, lo = from % 64;
    const int hi = std::min(64, lo + (to - from));
    uint64_t word = bits[i] >> lo;
    if (hi - lo < 64) word &= (uint64_t{1} << (hi - lo)) - 1;
    count += popcount(word);
    from += hi - lo;
  }
  return count;
}

bool test_bit(const uint64_t *bits, int i) {
  return (bits[i / 64] >> (i % 64)) & 1;
}

}  // namespace

void CameraMotion::find_components(int merge_blocks, bool single_region) {
  const int bx = blocks_x_, by = blocks_y_;
  // Growing the moving blocks by merge_blocks joins the parts of one mover
  // (an arm and a torso) and leaves a margin around each.  The grid is
  // grown as bits, 64 blocks to a word: along rows, then along columns.
  const int m = merge_blocks;
  const int nw = (bx + 63) / 64;
  const size_t grid_words = static_cast<size_t>(by) * nw;
  const uint64_t last_word_mask =
      bx % 64 ? (uint64_t{1} << (bx % 64)) - 1 : ~uint64_t{0};
  shift_scratch_.resize(nw);
  row_bits_.resize(grid_words);
  for (int y = 0; y < by; y++) {
    uint64_t *bits = row_bits_.data() + static_cast<size_t>(y) * nw;
    if (!row_moves_[y]) {
      std::fill(bits, bits + nw, 0);
      continue;
    }
    for (int i = 0; i < nw; i++) bits[i] = moving_row(y)[i];
    // Dilation by m as dilations by growing steps: radius r and step
    // s <= r + 1 give radius r + s with no gap.
    for (int r = 0; r < m;) {
      const int step = std::min(r + 1, m - r);
      shift_or(bits, nw, step, shift_scratch_.data());
      r += step;
    }
    bits[nw - 1] &= last_word_mask;
  }
  // The same steps along columns, whole rows of words at a time.
  grown_bits_.resize(grid_words);
  for (int r = 0; r < m;) {
    const int step = std::min(r + 1, m - r);
    // Row y + step lies step * nw words on: the grid as one array.
    const size_t shift = std::min(grid_words, static_cast<size_t>(step) * nw);
    uint64_t *out = row_bits_.data();
    const uint64_t *in = grown_bits_.data();
    std::copy(out, out + grid_words, grown_bits_.data());
    for (size_t k = shift; k < grid_words; k++) out[k] |= in[k - shift];
    for (size_t k = 0; k + shift < grid_words; k++) out[k] |= in[k + shift];
    r += step;
  }

  // Runs of grown blocks, joined with the overlapping runs of the row above.
  runs_.clear();
  auto root = [this](int i) {
    while (runs_[i].parent != i) {
      runs_[i].parent = runs_[runs_[i].parent].parent;
      i = runs_[i].parent;
    }
    return i;
  };
  size_t above_begin = 0, above_end = 0;
  for (int y = 0; y < by; y++) {
    const size_t row_begin = runs_.size();
    const uint64_t *g = row_bits_.data() + static_cast<size_t>(y) * nw;
    int x = next_bit(g, nw, 0, true);
    while (x < bx) {
      const int start = x;
      x = std::min(bx, next_bit(g, nw, start, false));
      const int index = static_cast<int>(runs_.size());
      runs_.push_back({y, start, x, index});
      // Both rows' runs are in order: the ones above that end before this
      // one starts are done with for the rest of the row too.
      while (above_begin < above_end && runs_[above_begin].x1 <= start)
        above_begin++;
      for (size_t j = above_begin; j < above_end && runs_[j].x0 < x; j++) {
        const int a = root(index), b = root(static_cast<int>(j));
        if (a != b) runs_[std::max(a, b)].parent = std::min(a, b);
      }
      x = x < bx ? next_bit(g, nw, x, true) : bx;
    }
    above_begin = row_begin;
    above_end = runs_.size();
  }

  components_.clear();
  std::vector<int> &component_of = scratch_index_;
  component_of.assign(runs_.size(), -1);
  for (size_t i = 0; i < runs_.size(); i++) {
    const int r = root(static_cast<int>(i));
    const Run &run = runs_[i];
    // The run's moving blocks; a run grown from the rows around it has none.
    const uint64_t *moving = moving_row(run.y);
    const int first = std::min(run.x1, next_bit(moving, nw, run.x0, true));
    const int last = first < run.x1 ? last_bit_before(moving, run.x1) : -1;
    const Component piece =
        first <= last
            ? Component{run.x0, run.y, run.x1,   run.y + 1,
                        first,  run.y, last + 1, run.y + 1}
            : Component{run.x0, run.y, run.x1, run.y + 1, bx, by, 0, 0};
    int &c = component_of[r];
    if (c < 0) {
      c = static_cast<int>(components_.size());
      components_.push_back(piece);
    } else {
      components_[c].take_in(piece);
    }
    runs_[i].parent = r;  // flattened: a run's root names its component
  }
  if (single_region && components_.size() > 1) {
    Component all = components_[0];
    for (const Component &c : components_) all.take_in(c);
    components_.assign(1, all);
    run_component_.assign(runs_.size(), 0);
    return;
  }

  // Column-run segmentation on top: components sharing columns are one
  // region (a head above shoulders, legs below a torso), because what is
  // measured is where motion begins and ends along the rows.
  std::vector<int> &merged_into = scratch_merge_;
  merged_into.resize(components_.size());
  for (size_t i = 0; i < components_.size(); i++)
    merged_into[i] = static_cast<int>(i);
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t i = 0; i < components_.size(); i++) {
      if (merged_into[i] != static_cast<int>(i)) continue;
      for (size_t j = i + 1; j < components_.size(); j++) {
        if (merged_into[j] != static_cast<int>(j)) continue;
        Component &a = components_[i];
        const Component &b = components_[j];
        if (b.x1 <= a.x0 || b.x0 >= a.x1) continue;
        a.take_in(b);
        merged_into[j] = static_cast<int>(i);
        changed = true;
      }
    }
  }
  // Renumber the survivors densely.
  std::vector<int> &renumbered = scratch_renumber_;
  renumbered.assign(components_.size(), -1);
  size_t kept = 0;
  for (size_t i = 0; i < components_.size(); i++) {
    if (merged_into[i] != static_cast<int>(i)) continue;
    renumbered[i] = static_cast<int>(kept);
    components_[kept++] = components_[i];
  }
  auto final_of = [&](int c) {
    while (merged_into[c] != c) c = merged_into[c];
    return renumbered[c];
  };
  run_component_.resize(runs_.size());
  for (size_t i = 0; i < runs_.size(); i++)
    run_component_[i] = final_of(component_of[runs_[i].parent]);
  components_.resize(kept);
}

namespace {

constexpr uint16_t kNoLabel = 0xffff;

}  // namespace

uint32_t CameraMotion::project_box(const ReldispPlane &frame,
                                   const PixelBox &box, int label, int x0,
                                   int x1, int y0, int y1, uint16_t gain_q8,
                                   Thresholds thresholds, uint8_t *mask,
                                   int mask_stride, uint16_t *column_count,
                                   uint32_t *column_mass, int32_t *row_count,
                                   float *row_mass) {
  const int w = width_, h = height_;
  const int r = radius_;
  const int taps = 2 * r + 1;
  const int bw = x1 - x0;
  // Byte i of a padded row is column first_x + i.
  const int first_x = x0 - r;
  const int diff_x0 = std::max(0, first_x);
  const int diff_x1 = std::min(w, x1 + r);

  // Each raw ring row is the padded difference row the horizontal filter
  // reads: the difference is written once, where it is used.
  const size_t padded_width = static_cast<size_t>(bw) + 2 * r;
  raw_ring_.resize(static_cast<size_t>(taps) * padded_width);
  ring_.resize(static_cast<size_t>(taps) * bw);
  filtered_row_.resize(bw);
  mask_row_.resize(bw);

  int next_row = std::max(0, y0 - r);
  uint32_t moving = 0;
  for (int y = y0; y < y1; y++) {
    const int needed = std::min(y + r, h - 1);
    for (; next_row <= needed; next_row++) {
      const size_t slot = static_cast<size_t>(next_row % taps);
      uint8_t *padded = raw_ring_.data() + slot * padded_width;
      uint8_t *diff = padded + (diff_x0 - first_x);
      kernels::difference(
          frame.data + static_cast<ptrdiff_t>(next_row) * frame.stride +
              diff_x0,
          reference_data_ + next_row * reference_stride_ + diff_x0, gain_q8,
          diff, diff_x1 - diff_x0);
      // Outside the frame the filter sees the edge pixel repeated.
      for (int i = 0; i < diff_x0 - first_x; i++) padded[i] = diff[0];
      for (int i = diff_x1 - first_x; i < bw + 2 * r; i++)
        padded[i] = diff[diff_x1 - diff_x0 - 1];
      kernels::filter_row(padded, kernel_h_.data(), taps, bw,
                          ring_.data() + slot * bw);
    }

    const uint16_t *rows[kMaxTaps];
    for (int k = -r; k <= r; k++) {
      const int j = std::clamp(y + k, 0, h - 1);
      rows[k + r] = ring_.data() + static_cast<size_t>(j % taps) * bw;
    }
    const uint8_t *raw =
        raw_ring_.data() + static_cast<size_t>(y % taps) * padded_width + r;
    uint16_t *filtered = filtered_row_.data();
    uint32_t mass = 0;
    int count;
    if (!box.shared && !mask) {
      // The common case in one pass: no pixel to take away, no mask.
      count = kernels::filter_column_and_project(
          rows, kernel_v_.data(), taps, raw, bw, thresholds.filtered_q8,
          thresholds.raw_minimum, column_count, column_mass, &mass, filtered);
    } else {
      kernels::filter_column(rows, kernel_v_.data(), taps, bw, filtered);
      if (box.shared) {
        // Pixels of another region in this box are not this region's.
        const uint16_t *labels =
            pixel_labels_.data() +
            static_cast<size_t>(y / kBlockSize) * blocks_x_;
        for (int i = 0; i < bw; i++)
          if (labels[(x0 + i) / kBlockSize] != label) filtered[i] = 0;
      }
      uint8_t *mask_row =
          mask ? (box.shared
                      ? mask_row_.data()
                      : mask + static_cast<ptrdiff_t>(y) * mask_stride + x0)
               : nullptr;
      count = kernels::threshold_and_project(
          filtered, raw, bw, thresholds.filtered_q8, thresholds.raw_minimum,
          column_count, column_mass, &mass, mask_row);
    }
    if (mask && box.shared) {
      uint8_t *out = mask + static_cast<ptrdiff_t>(y) * mask_stride + x0;
      for (int i = 0; i < bw; i++) out[i] |= mask_row_[i];
    }
    if (row_count) {
      row_count[y - y0] = count;
      row_mass[y - y0] = static_cast<float>(mass);
    }
    moving += static_cast<uint32_t>(count);
  }
  return moving;
}

namespace {

// The index of the first (last) entry of count[from, to) reaching minimum,
// or -1.
template <typename Count>
int first_reaching(const Count *count, int from, int to, int minimum) {
  for (int i = from; i < to; i++)
    if (count[i] >= minimum) return i;
  return -1;
}

template <typename Count>
int last_reaching(const Count *count, int from, int to, int minimum) {
  for (int i = to - 1; i >= from; i--)
    if (count[i] >= minimum) return i;
  return -1;
}

}  // namespace

uint32_t CameraMotion::project_bands(const ReldispPlane &frame,
                                     const PixelBox &box, int label,
                                     const MotionSettings &settings,
                                     uint16_t gain_q8, Thresholds thresholds) {
  const int bw = box.x1 - box.x0, bh = box.y1 - box.y0;
  // A band must reach this far past the first moving column (row) for the
  // sub-pixel search.
  const int room = radius_ + 3;
  uint16_t *counts = column_count16_.data();
  uint32_t *masses = column_mass32_.data();
  // Strips of columns in one call each, where no pixel is another
  // region's; row sums are added, so they start from zero.
  const kernels::StripInput strip{frame.data,
                                  frame.stride,
                                  reference_data_,
                                  reference_stride_,
                                  width_,
                                  height_,
                                  gain_q8,
                                  kernel_h_.data(),
                                  kernel_v_.data(),
                                  radius_,
                                  thresholds.filtered_q8,
                                  thresholds.raw_minimum};
  auto project = [&](int x0, int x1, int y0, int y1, uint16_t *column_count,
                     uint32_t *column_mass, int32_t *row_count,
                     float *row_mass) {
    if (box.shared) {
      project_box(frame, box, label, box.x0 + x0, box.x0 + x1, box.y0 + y0,
                  box.y0 + y1, gain_q8, thresholds, nullptr, 0, column_count,
                  column_mass, row_count, row_mass);
      return;
    }
    // Row masses are added up in integers, and made floats once.
    uint32_t *row_mass32 = nullptr;
    if (row_count) {
      std::fill(row_count, row_count + (y1 - y0), 0);
      band_row_mass32_.assign(y1 - y0, 0);
      row_mass32 = band_row_mass32_.data();
    }
    for (int x = x0; x < x1; x += kernels::kStripWidth)
      kernels::project_strip(strip, box.x0 + x,
                             std::min(kernels::kStripWidth, x1 - x),
                             box.y0 + y0, box.y0 + y1, column_count + (x - x0),
                             column_mass + (x - x0), row_count, row_mass32);
    if (row_count)
      for (int y = 0; y < y1 - y0; y++)
        row_mass[y] = static_cast<float>(row_mass32[y]);
  };

  // Strips of columns from the left until the left-most moving column is
  // found with room behind it; the same from the right.
  int left = 0, right = bw;
  while (left < right) {
    const int end = std::min(right, left + kBandWidth);
    project(left, end, 0, bh, counts + left, masses + left, nullptr, nullptr);
    left = end;
    const int f = first_reaching(counts, 0, left, settings.min_pixels);
    if (f >= 0 && left >= f + room) break;
  }
  while (right > left) {
    const int start = std::max(left, right - kBandWidth);
    project(start, right, 0, bh, counts + start, masses + start, nullptr,
            nullptr);
    right = start;
    const int l = last_reaching(counts, right, bw, settings.min_pixels);
    if (l >= 0 && right <= l - room) break;
  }

  int moving_columns = 0;
  for (int x = 0; x < bw; x++)
    moving_columns += counts[x] >= settings.min_pixels;
  const int row_minimum =
      std::max(1, std::min(settings.min_pixels, moving_columns));

  // Strips of rows from the top and the bottom, across the whole box; their
  // column sums are not needed.
  band_count16_.assign(bw, 0);
  band_mass32_.assign(bw, 0);
  int top = 0, bottom = bh;
  while (top < bottom) {
    const int end = std::min(bottom, top + kBandWidth);
    project(0, bw, top, end, band_count16_.data(), band_mass32_.data(),
            row_count_.data() + top, row_mass_.data() + top);
    top = end;
    const int f = first_reaching(row_count_.data(), 0, top, row_minimum);
    if (f >= 0 && top >= f + room) break;
  }
  while (bottom > top) {
    const int start = std::max(top, bottom - kBandWidth);
    project(0, bw, start, bottom, band_count16_.data(), band_mass32_.data(),
            row_count_.data() + start, row_mass_.data() + start);
    bottom = start;
    const int l = last_reaching(row_count_.data(), bottom, bh, row_minimum);
    if (l >= 0 && bottom <= l - room) break;
  }

  // The bands' moving pixels are counted: the column bands' in their
  // columns, the row bands' in the columns between.
  uint32_t moving = 0;
  for (int x = 0; x < bw; x++)
    moving += x < left || x >= right ? counts[x] : band_count16_[x];
  if (left >= right || top >= bottom) return moving;
  // The interior was not filtered: its moving pixels are estimated from the
  // coarse pass, as the region's moving-block area inside it times the
  // share of that area that moves in the bands.
  const int rects[2][4] = {
      {box.x0 + left, box.x0 + right, box.y0 + top, box.y0 + bottom},
      {box.x0, box.x1, box.y0, box.y1}};
  uint64_t areas[2];
  if (box.shared) {
    moving_block_areas(label, rects, 2, areas);
  } else {
    // No other region's blocks lie in a box nothing else overlaps.
    areas[0] = moving_block_area(rects[0]);
    areas[1] = moving_block_area(rects[1]);
  }
  const uint64_t inside = areas[0], in_box = areas[1];
  const uint64_t in_bands = in_box - inside;
  const double share =
      in_bands > 0 ? std::min(1.0, static_cast<double>(moving) / in_bands)
                   : 1.0;
  return moving + static_cast<uint32_t>(std::lround(share * inside));
}

namespace {

// Words in a row of the block grid at the largest frame side.
constexpr int kMaxGridWords = (RELDISP_MAX_FRAME_SIDE / kBlockSize + 63) / 64;

// A pixel rectangle's whole and cut blocks along x.
struct BlockSpan {
  int x0, x1, y0, y1;
  int whole_begin, whole_end;
  int cut[2], n_cut;
  BlockSpan(int x0_, int x1_, int y0_, int y1_)
      : x0(x0_), x1(x1_), y0(y0_), y1(y1_), n_cut(0) {
    whole_begin = (x0 + kBlockSize - 1) / kBlockSize;
    whole_end = x1 / kBlockSize;
    if (x0 % kBlockSize) cut[n_cut++] = x0 / kBlockSize;
    if (x1 % kBlockSize && (n_cut == 0 || cut[0] != (x1 - 1) / kBlockSize))
      cut[n_cut++] = (x1 - 1) / kBlockSize;
  }
  // The area of the cut blocks in [bx0, bx1) that move, in rows rows.
  uint64_t cut_area(const uint64_t *moving, int bx0, int bx1, int rows) const;
};

int overlap(int a0, int a1, int b0, int b1) {
  return std::max(0, std::min(a1, b1) - std::max(a0, b0));
}

uint64_t BlockSpan::cut_area(const uint64_t *moving, int bx0, int bx1,
                             int rows) const {
  uint64_t area = 0;
  for (int c = 0; c < n_cut; c++) {
    const int b = cut[c];
    if (b >= bx0 && b < bx1 && test_bit(moving, b))
      area += static_cast<uint64_t>(
                  overlap(b * kBlockSize, (b + 1) * kBlockSize, x0, x1)) *
              rows;
  }
  return area;
}

}  // namespace

uint64_t CameraMotion::moving_block_area(const int (&rect)[4]) const {
  const BlockSpan s(rect[0], rect[1], rect[2], rect[3]);
  if (s.x0 >= s.x1 || s.y0 >= s.y1) return 0;
  // The whole blocks' columns as a mask, the same for every row.
  const int first_word = s.whole_begin / 64;
  const int end_word = std::max(first_word, (s.whole_end + 63) / 64);
  uint64_t masks[kMaxGridWords];
  for (int i = first_word; i < end_word; i++) {
    const int lo = std::max(s.whole_begin - 64 * i, 0);
    const int hi = std::min(s.whole_end - 64 * i, 64);
    masks[i - first_word] =
        hi <= lo ? 0
                 : (hi - lo == 64 ? ~uint64_t{0}
                                  : ((uint64_t{1} << (hi - lo)) - 1) << lo);
  }
  uint64_t area = 0;
  for (int by = s.y0 / kBlockSize; by <= (s.y1 - 1) / kBlockSize; by++) {
    const int rows =
        overlap(by * kBlockSize, (by + 1) * kBlockSize, s.y0, s.y1);
    const uint64_t *moving = moving_row(by);
    int whole = 0;
    for (int i = first_word; i < end_word; i++)
      whole += popcount(moving[i] & masks[i - first_word]);
    area += static_cast<uint64_t>(whole) * kBlockSize * rows +
            s.cut_area(moving, 0, blocks_x_, rows);
  }
  return area;
}

void CameraMotion::moving_block_areas(int label, const int (*rects)[4],
                                      int n_rects, uint64_t *areas) const {
  // Whole blocks are counted a row at a time; at most two are cut.
  BlockSpan spans[2] = {BlockSpan(0, 0, 0, 0), BlockSpan(0, 0, 0, 0)};
  for (int k = 0; k < n_rects; k++) {
    spans[k] = BlockSpan(rects[k][0], rects[k][1], rects[k][2], rects[k][3]);
    areas[k] = 0;
  }
  for (size_t i = 0; i < runs_.size(); i++) {
    const Run &run = runs_[i];
    if (run_component_[i] != label) continue;
    const uint64_t *moving = moving_row(run.y);
    for (int k = 0; k < n_rects; k++) {
      const BlockSpan &s = spans[k];
      if (s.x0 >= s.x1) continue;
      const int rows =
          overlap(run.y * kBlockSize, (run.y + 1) * kBlockSize, s.y0, s.y1);
      if (!rows) continue;
      const int whole = count_bits(moving, std::max(run.x0, s.whole_begin),
                                   std::min(run.x1, s.whole_end));
      areas[k] += static_cast<uint64_t>(whole) * kBlockSize * rows +
                  s.cut_area(moving, run.x0, run.x1, rows);
    }
  }
}

bool CameraMotion::measure_component(const ReldispPlane &frame,
                                     const PixelBox &box, int label,
                                     const MotionSettings &settings,
                                     uint16_t gain_q8, Thresholds thresholds,
                                     uint8_t *mask, int mask_stride,
                                     ReldispRegion &region) {
  const int w = width_, h = height_;
  const int bw = box.x1 - box.x0, bh = box.y1 - box.y0;
  column_count16_.assign(bw, 0);
  column_mass32_.assign(bw, 0);
  row_count_.assign(bh, 0);
  row_mass_.assign(bh, 0.0f);

  // A large region needs the full-resolution pass only near its edges,
  // where its extremities are; a mask needs every pixel.
  const bool banded = !mask && bw >= kBandedMinimum && bh >= kBandedMinimum;
  const uint32_t moving =
      banded ? project_bands(frame, box, label, settings, gain_q8, thresholds)
             : project_box(frame, box, label, box.x0, box.x1, box.y0, box.y1,
                           gain_q8, thresholds, mask, mask_stride,
                           column_count16_.data(), column_mass32_.data(),
                           row_count_.data(), row_mass_.data());
  if (moving < static_cast<uint32_t>(std::max(1, settings.min_area)))
    return false;

  column_count_.resize(bw);
  column_mass_.resize(bw);
  int moving_columns = 0;
  for (int x = 0; x < bw; x++) {
    column_count_[x] = column_count16_[x];
    column_mass_[x] = static_cast<float>(column_mass32_[x]);
    moving_columns += column_count_[x] >= settings.min_pixels;
  }

  const int search_radius = radius_ + 2;
  int first_column, last_column, first_row, last_row;
  double x0, x1, y0, y1;
  if (!profile_extremities(column_count_.data(), column_mass_.data(), bw,
                           settings.min_pixels, search_radius, first_column,
                           last_column, x0, x1))
    return false;
  // Motion only a column or two wide (a slow edge moving less than a pixel)
  // puts fewer than min_pixels in any row: a row then needs a moving pixel
  // in as many columns as move.
  const int row_minimum =
      std::max(1, std::min(settings.min_pixels, moving_columns));
  if (!profile_extremities(row_count_.data(), row_mass_.data(), bh, row_minimum,
                           search_radius, first_row, last_row, y0, y1))
    return false;

  const int margin = settings.border_margin;
  region.x0 = box.x0 + x0;
  region.x1 = box.x0 + x1;
  region.y0 = box.y0 + y0;
  region.y1 = box.y0 + y1;
  region.moving_pixels = moving;
  region.left_at_border = box.x0 + first_column <= margin;
  region.right_at_border = w - 1 - (box.x0 + last_column) <= margin;
  region.top_at_border = box.y0 + first_row <= margin;
  region.bottom_at_border = h - 1 - (box.y0 + last_row) <= margin;
  region.object = -1;
  return true;
}

void CameraMotion::analyse(const ReldispPlane &frame,
                           const MotionSettings &settings, bool borrow,
                           ReldispCameraMotion &out,
                           std::vector<ReldispRegion> &regions, uint8_t *mask,
                           int mask_stride) {
  prepare_kernel(settings.blur_sigma);
  const int w = width_;
  const int h = height_;
  const int r = radius_;

  // Before the pass below replaces the reference.
  const NoiseEstimate noise = estimate_noise(frame);
  const double noise_sigma = noise.sigma;
  const double threshold =
      settings.threshold > 0
          ? settings.threshold
          : automatic_threshold(noise_sigma, settings.noise_factor);
  // The filtered difference is in 1/256 grey levels; a pixel's own
  // difference (whole grey levels) passes when it is above the threshold.
  Thresholds thresholds;
  thresholds.filtered_q8 =
      static_cast<uint16_t>(std::min(65280L, std::lround(threshold * 256.0)));
  thresholds.raw_minimum =
      static_cast<uint8_t>(std::min(255, thresholds.filtered_q8 / 256 + 1));

  const double block_noise =
      kHalfNormalMean * noise_sigma +
      std::min(kBlockNoiseFactor, settings.noise_factor) *
          kHalfNormalDeviation * noise_sigma / kBlockSize;
  const double block_threshold =
      std::min(threshold, std::max(0.5 * threshold, block_noise));
  coarse_pass(frame, noise.gain_q8, block_threshold, !borrow);
  const int merge_blocks =
      (settings.merge_distance + 2 * kBlockSize - 1) / (2 * kBlockSize);
  find_components(merge_blocks, settings.single_region);

  // Each component's pixel box, with room for the filter and for the
  // sub-pixel search beyond its blocks.
  const int pad = r + 2;
  boxes_.clear();
  for (const Component &c : components_) {
    // The grown blocks join the pieces of a mover; what moves is measured
    // around its moving blocks, one block beyond them for motion too faint
    // to make its own block move.
    const int bx0 = std::max(c.x0, c.active_x0 - 1);
    const int by0 = std::max(c.y0, c.active_y0 - 1);
    const int bx1 = std::min(c.x1, c.active_x1 + 1);
    const int by1 = std::min(c.y1, c.active_y1 + 1);
    PixelBox b;
    b.x0 = std::max(0, bx0 * kBlockSize - pad);
    b.y0 = std::max(0, by0 * kBlockSize - pad);
    b.x1 = std::min(w, bx1 * kBlockSize + pad);
    b.y1 = std::min(h, by1 * kBlockSize + pad);
    b.shared = false;
    boxes_.push_back(b);
  }
  bool any_shared = false;
  for (size_t i = 0; i < boxes_.size(); i++)
    for (size_t j = i + 1; j < boxes_.size(); j++) {
      PixelBox &a = boxes_[i], &b = boxes_[j];
      if (a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1) {
        a.shared = b.shared = true;
        any_shared = true;
      }
    }
  if (any_shared) {
    // Which component each block belongs to, for the shared boxes.
    pixel_labels_.assign(static_cast<size_t>(blocks_x_) * blocks_y_, kNoLabel);
    for (size_t i = 0; i < runs_.size(); i++) {
      const Run &run = runs_[i];
      uint16_t *row =
          pixel_labels_.data() + static_cast<size_t>(run.y) * blocks_x_;
      const auto label =
          static_cast<uint16_t>(std::min<int>(run_component_[i], kNoLabel - 1));
      for (int x = run.x0; x < run.x1; x++) row[x] = label;
    }
  }

  if (mask)
    for (int y = 0; y < h; y++)
      std::memset(mask + static_cast<ptrdiff_t>(y) * mask_stride, 0, w);

  // The largest components first, so that a frame of specks still measures
  // the movers.
  order_.resize(components_.size());
  for (size_t i = 0; i < order_.size(); i++) order_[i] = static_cast<int>(i);
  std::sort(order_.begin(), order_.end(), [this](int a, int b) {
    const Component &p = components_[a], &q = components_[b];
    return (p.x1 - p.x0) * (p.y1 - p.y0) > (q.x1 - q.x0) * (q.y1 - q.y0);
  });
  regions.clear();
  for (int i : order_) {
    if (regions.size() >= static_cast<size_t>(kMaxRegions)) break;
    ReldispRegion region;
    if (measure_component(frame, boxes_[i], std::min(i, kNoLabel - 1), settings,
                          noise.gain_q8, thresholds, mask, mask_stride, region))
      regions.push_back(region);
  }
  std::sort(regions.begin(), regions.end(),
            [](const ReldispRegion &a, const ReldispRegion &b) {
              return a.x0 < b.x0;
            });
  if (borrow) {
    set_reference(frame.data, frame.stride, true);
  } else {
    std::swap(reference_, next_reference_);
    set_reference(reference_.data(), w, false);
  }

  std::memset(&out, 0, sizeof(out));
  out.threshold = threshold;
  out.noise_sigma = noise_sigma;
  out.brightness_gain = noise.gain;
  out.brightness_shift = noise.shift;
  // An exposure jump moves every pixel: the whole frame "moves", so no
  // extremity in it means anything.
  out.brightness_change = std::fabs(noise.gain - 1.0) > kBrightnessJump ||
                          std::fabs(noise.shift) >= kBrightnessChangeLevel;
  if (regions.empty()) return;

  // The camera's motion is the union of its regions.
  set_motion_box(out, region_union(regions.data(), regions.size()));
}

void set_motion_box(ReldispCameraMotion &m, const ReldispRegion &region) {
  m.motion = 1;
  m.x0 = region.x0;
  m.y0 = region.y0;
  m.x1 = region.x1;
  m.y1 = region.y1;
  m.moving_pixels = region.moving_pixels;
  m.left_at_border = region.left_at_border;
  m.right_at_border = region.right_at_border;
  m.top_at_border = region.top_at_border;
  m.bottom_at_border = region.bottom_at_border;
}

ReldispRegion region_union(const ReldispRegion *regions, size_t n) {
  ReldispRegion u = regions[0];
  for (size_t k = 1; k < n; k++) {
    const ReldispRegion &g = regions[k];
    if (g.x0 < u.x0) {
      u.x0 = g.x0;
      u.left_at_border = g.left_at_border;
    }
    if (g.x1 > u.x1) {
      u.x1 = g.x1;
      u.right_at_border = g.right_at_border;
    }
    if (g.y0 < u.y0) {
      u.y0 = g.y0;
      u.top_at_border = g.top_at_border;
    }
    if (g.y1 > u.y1) {
      u.y1 = g.y1;
      u.bottom_at_border = g.bottom_at_border;
    }
    u.moving_pixels += g.moving_pixels;
  }
  return u;
}

}  // namespace reldisp
