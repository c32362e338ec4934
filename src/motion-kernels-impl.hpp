// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The bodies of the motion kernels, included once per instruction set
// (motion-kernels-baseline.cpp, motion-kernels-avx2.cpp) with
// RELDISP_KERNELS_VARIANT naming the namespace; written for the vectoriser.

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <type_traits>

#include "motion-kernels.hpp"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace reldisp {
namespace kernels {
namespace RELDISP_KERNELS_VARIANT {

namespace {

// kernels::scaled() spelled out: an inline function used here would be
// emitted with AVX2 instructions in the AVX2 build, and the linker may then
// hand that copy to the baseline code too.
inline uint8_t compensated_difference(uint8_t a, uint8_t reference,
                                      uint16_t gain_q8) {
  uint32_t b = (static_cast<uint32_t>(reference) * gain_q8 + 128) >> 8;
  b = b > 255 ? 255 : b;
  return static_cast<uint8_t>(a > b ? a - b : b - a);
}

}  // namespace

namespace {

#if defined(__AVX2__)
// GCC folds each load into both subtractions that use it, so every vector
// is read twice; the coarse pass is bound by its loads (read once, the
// whole core ran about 10 % faster, docs/performance.md).
inline void keep_in_registers(__m256i &a, __m256i &b) {
#if defined(__GNUC__)
  __asm__("" : "+x"(a), "+x"(b));
#else
  (void)a;
  (void)b;
#endif
}

// |c - r| over 32 pixels from 32 * j, byte pairs summed; c copied to o.
template <bool kCopy>
inline __m256i pair_sums(const uint8_t *c, const uint8_t *r, uint8_t *o, int j,
                         __m256i ones8) {
  __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i *>(c + 32 * j));
  __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i *>(r + 32 * j));
  if (kCopy) _mm256_storeu_si256(reinterpret_cast<__m256i *>(o + 32 * j), a);
  keep_in_registers(a, b);
  const __m256i d =
      _mm256_or_si256(_mm256_subs_epu8(a, b), _mm256_subs_epu8(b, a));
  return _mm256_maddubs_epi16(d, ones8);
}
#endif

// The coarse pass's body; kCopy says whether cur is copied into copy.
template <bool kCopy>
bool moving_blocks_rows(const uint8_t *__restrict cur, ptrdiff_t cur_stride,
                        const uint8_t *__restrict ref, ptrdiff_t ref_stride,
                        uint8_t *__restrict copy, ptrdiff_t copy_stride,
                        int rows, uint16_t gain_q8, uint32_t limit,
                        uint32_t last_limit, uint64_t *__restrict bits,
                        int width) {
  const int blocks = (width + 3) / 4;
  const int words = (blocks + 63) / 64;
  for (int i = 0; i < words; i++) bits[i] = 0;
  int x = 0;
#if defined(__AVX2__)
  if (gain_q8 == 256) {
    // Byte pairs summed into 16 bits row by row (a block of four rows stays
    // below 4 * 2 * 255), then pairs of pairs into 32 bits: lane i holds
    // block i, so eight blocks' flags come out of one comparison.  Whole
    // rows in turn are two streams the hardware prefetcher follows;
    // walking the four rows together was slower.  kChunk pixels at a time
    // keep the pair sums in a small buffer; rows split in two (chunks of
    // 1024 at 1080p) were much slower (docs/performance.md).
    constexpr int kChunk = 4096;
    __m256i pairs[kChunk / 32];
    const __m256i ones8 = _mm256_set1_epi8(1);
    const __m256i ones16 = _mm256_set1_epi16(1);
    const __m256i limits = _mm256_set1_epi32(static_cast<int>(limit));
    const int vector_width = width / 32 * 32;
    for (int x0 = 0; x0 < vector_width; x0 += kChunk) {
      const int n = std::min(kChunk, vector_width - x0) / 32;
      for (int k = 0; k < rows; k++) {
        const uint8_t *c = cur + k * cur_stride + x0;
        const uint8_t *r = ref + k * ref_stride + x0;
        uint8_t *o = kCopy ? copy + k * copy_stride + x0 : nullptr;
        // The same row of the next row of blocks: frames too large for the
        // cache come from memory, and the hardware prefetcher does not look
        // that far ahead.
        const uint8_t *c_next = c + rows * cur_stride;
        const uint8_t *r_next = r + rows * ref_stride;
        for (int j = 0; j < n; j += 2) {
          _mm_prefetch(reinterpret_cast<const char *>(c_next + 32 * j),
                       _MM_HINT_T0);
          _mm_prefetch(reinterpret_cast<const char *>(r_next + 32 * j),
                       _MM_HINT_T0);
        }
        if (k == 0) {
          for (int j = 0; j < n; j++)
            pairs[j] = pair_sums<kCopy>(c, r, o, j, ones8);
        } else {
          for (int j = 0; j < n; j++)
            pairs[j] =
                _mm256_add_epi16(pairs[j], pair_sums<kCopy>(c, r, o, j, ones8));
        }
      }
      for (int j = 0; j < n; j++) {
        const int first = (x0 + 32 * j) / 4;  // of the eight blocks
        const __m256i above =
            _mm256_cmpgt_epi32(_mm256_madd_epi16(pairs[j], ones16), limits);
        const auto eight = static_cast<uint64_t>(static_cast<unsigned>(
            _mm256_movemask_ps(_mm256_castsi256_ps(above))));
        bits[first / 64] |= eight << (first % 64);
      }
    }
    x = vector_width;
  }
#endif
  // The rest (all of it without AVX2 or with a gain), a block at a time.
  for (int b = x / 4; b < blocks; b++) {
    const int x1 = std::min(width, 4 * b + 4);
    uint32_t sum = 0;
    for (int k = 0; k < rows; k++) {
      const uint8_t *c = cur + k * cur_stride;
      const uint8_t *r = ref + k * ref_stride;
      if (gain_q8 == 256) {
        for (int i = 4 * b; i < x1; i++)
          sum += c[i] > r[i] ? c[i] - r[i] : r[i] - c[i];
      } else {
        for (int i = 4 * b; i < x1; i++)
          sum += compensated_difference(c[i], r[i], gain_q8);
      }
    }
    if (sum > (x1 - 4 * b == 4 ? limit : last_limit))
      bits[b / 64] |= uint64_t{1} << (b % 64);
  }
  if (kCopy) {
    for (int k = 0; k < rows; k++)
      std::copy(cur + k * cur_stride + x, cur + k * cur_stride + width,
                copy + k * copy_stride + x);
  }
  uint64_t any = 0;
  for (int i = 0; i < words; i++) any |= bits[i];
  return any != 0;
}

}  // namespace

bool moving_blocks(const uint8_t *cur, ptrdiff_t cur_stride, const uint8_t *ref,
                   ptrdiff_t ref_stride, uint8_t *copy, ptrdiff_t copy_stride,
                   int rows, uint16_t gain_q8, uint32_t limit,
                   uint32_t last_limit, uint64_t *bits, int width) {
  if (copy)
    return moving_blocks_rows<true>(cur, cur_stride, ref, ref_stride, copy,
                                    copy_stride, rows, gain_q8, limit,
                                    last_limit, bits, width);
  return moving_blocks_rows<false>(cur, cur_stride, ref, ref_stride, nullptr, 0,
                                   rows, gain_q8, limit, last_limit, bits,
                                   width);
}

void difference(const uint8_t *__restrict cur, const uint8_t *__restrict ref,
                uint16_t gain_q8, uint8_t *__restrict diff, int width) {
  if (gain_q8 == 256) {
    for (int x = 0; x < width; x++) {
      const uint8_t a = cur[x], b = ref[x];
      diff[x] = a > b ? a - b : b - a;
    }
    return;
  }
  for (int x = 0; x < width; x++)
    diff[x] = compensated_difference(cur[x], ref[x], gain_q8);
}

namespace {

// Calls f with std::integral_constant<int, R> for the radii that have a
// fixed-size version (the taps unroll and stay in registers, and the
// kernel's symmetry halves the multiplies); false for the others.
template <typename F>
bool with_fixed_radius(int taps, F &&f) {
  switch (taps) {
    case 3:
      f(std::integral_constant<int, 1>());
      return true;
    case 5:
      f(std::integral_constant<int, 2>());
      return true;
    case 7:
      f(std::integral_constant<int, 3>());
      return true;
    case 9:
      f(std::integral_constant<int, 4>());
      return true;
    default:
      return false;
  }
}

template <int R>
void filter_row_fixed(const uint8_t *__restrict padded,
                      const uint16_t *__restrict weights, int width,
                      uint16_t *__restrict out) {
  uint16_t w[R + 1];
  for (int k = 0; k <= R; k++) w[k] = weights[R + k];
  for (int x = 0; x < width; x++) {
    const uint8_t *p = padded + x + R;
    uint16_t acc = static_cast<uint16_t>(w[0] * p[0]);
    for (int k = 1; k <= R; k++)
      acc = static_cast<uint16_t>(acc + w[k] * (p[-k] + p[k]));
    out[x] = static_cast<uint16_t>((acc + 32) >> 6);
  }
}

// The vertical taps of one output row, symmetric around the centre row.
template <int R>
struct ColumnTaps {
  uint16_t w[R + 1];
  const uint16_t *above[R + 1];
  const uint16_t *below[R + 1];

  ColumnTaps(const uint16_t *const *rows, const uint16_t *weights) {
    for (int k = 0; k <= R; k++) {
      w[k] = weights[R + k];
      above[k] = rows[R - k];
      below[k] = rows[R + k];
    }
  }
  uint16_t at(int x) const {
    uint16_t acc = static_cast<uint16_t>(w[0] * below[0][x]);
    for (int k = 1; k <= R; k++)
      acc = static_cast<uint16_t>(acc + w[k] * (above[k][x] + below[k][x]));
    return acc;
  }
};

// One filtered pixel into the projections: moving when above the threshold
// with its own difference too; its value counts in the mass when above.
inline void project(uint16_t v, uint8_t raw, uint16_t threshold,
                    uint8_t raw_minimum, uint16_t &column_count,
                    uint32_t &column_mass, uint32_t &count, uint32_t &mass) {
  const uint16_t above = v > threshold;
  const uint16_t moving = above & (raw >= raw_minimum);
  const uint32_t kept = above ? v : 0;
  column_count = static_cast<uint16_t>(column_count + moving);
  column_mass += kept;
  count += moving;
  mass += kept;
}

template <int R>
void filter_column_fixed(const uint16_t *const *rows,
                         const uint16_t *__restrict weights, int width,
                         uint16_t *__restrict out) {
  const ColumnTaps<R> taps(rows, weights);
  for (int x = 0; x < width; x++) out[x] = taps.at(x);
}

template <int R>
int filter_column_and_project_fixed(const uint16_t *const *rows,
                                    const uint16_t *__restrict weights,
                                    const uint8_t *__restrict raw, int width,
                                    uint16_t threshold, uint8_t raw_minimum,
                                    uint16_t *__restrict column_count,
                                    uint32_t *__restrict column_mass,
                                    uint32_t *row_mass) {
  const ColumnTaps<R> taps(rows, weights);
  uint32_t count = 0, mass = 0;
  for (int x = 0; x < width; x++)
    project(taps.at(x), raw[x], threshold, raw_minimum, column_count[x],
            column_mass[x], count, mass);
  *row_mass = mass;
  return static_cast<int>(count);
}

}  // namespace

void filter_row(const uint8_t *__restrict padded,
                const uint16_t *__restrict weights, int taps, int width,
                uint16_t *__restrict out) {
  if (with_fixed_radius(taps, [&](auto r) {
        filter_row_fixed<decltype(r)::value>(padded, weights, width, out);
      }))
    return;
  for (int x = 0; x < width; x++) out[x] = 0;
  for (int k = 0; k < taps; k++) {
    const uint16_t w = weights[k];
    if (!w) continue;
    const uint8_t *src = padded + k;
    for (int x = 0; x < width; x++)
      out[x] = static_cast<uint16_t>(out[x] + w * src[x]);
  }
  for (int x = 0; x < width; x++)
    out[x] = static_cast<uint16_t>((out[x] + 32) >> 6);
}

void filter_column(const uint16_t *const *rows,
                   const uint16_t *__restrict weights, int taps, int width,
                   uint16_t *__restrict out) {
  if (with_fixed_radius(taps, [&](auto r) {
        filter_column_fixed<decltype(r)::value>(rows, weights, width, out);
      }))
    return;
  const uint16_t *first = rows[0];
  const uint16_t w0 = weights[0];
  for (int x = 0; x < width; x++) out[x] = static_cast<uint16_t>(w0 * first[x]);
  for (int k = 1; k < taps; k++) {
    const uint16_t w = weights[k];
    if (!w) continue;
    const uint16_t *__restrict src = rows[k];
    for (int x = 0; x < width; x++)
      out[x] = static_cast<uint16_t>(out[x] + w * src[x]);
  }
}

int threshold_and_project(const uint16_t *__restrict filtered,
                          const uint8_t *__restrict raw, int width,
                          uint16_t threshold, uint8_t raw_minimum,
                          uint16_t *__restrict column_count,
                          uint32_t *__restrict column_mass, uint32_t *row_mass,
                          uint8_t *__restrict mask) {
  uint32_t count = 0, mass = 0;
  for (int x = 0; x < width; x++)
    project(filtered[x], raw[x], threshold, raw_minimum, column_count[x],
            column_mass[x], count, mass);
  if (mask) {
    for (int x = 0; x < width; x++)
      mask[x] = (filtered[x] > threshold && raw[x] >= raw_minimum) ? 255 : 0;
  }
  *row_mass = mass;
  return static_cast<int>(count);
}

int filter_column_and_project(const uint16_t *const *rows,
                              const uint16_t *__restrict weights, int taps,
                              const uint8_t *__restrict raw, int width,
                              uint16_t threshold, uint8_t raw_minimum,
                              uint16_t *__restrict column_count,
                              uint32_t *__restrict column_mass,
                              uint32_t *row_mass, uint16_t *scratch) {
  int count = 0;
  if (with_fixed_radius(taps, [&](auto r) {
        count = filter_column_and_project_fixed<decltype(r)::value>(
            rows, weights, raw, width, threshold, raw_minimum, column_count,
            column_mass, row_mass);
      }))
    return count;
  filter_column(rows, weights, taps, width, scratch);
  return threshold_and_project(scratch, raw, width, threshold, raw_minimum,
                               column_count, column_mass, row_mass, nullptr);
}

namespace {

// Row y (clamped to the frame) of the difference, columns first ..
// first + count - 1 with the frame's edge columns repeated.
void strip_difference_row(const StripInput &in, int first, int count, int y,
                          uint8_t *out) {
  const int row = std::clamp(y, 0, in.height - 1);
  const uint8_t *c = in.cur + static_cast<ptrdiff_t>(row) * in.cur_stride;
  const uint8_t *r = in.ref + static_cast<ptrdiff_t>(row) * in.ref_stride;
  for (int i = 0; i < count; i++) {
    const int x = std::clamp(first + i, 0, in.width - 1);
    out[i] = compensated_difference(c[x], r[x], in.gain_q8);
  }
}

// Any radius, one instruction set: a ring of difference and filtered rows.
uint32_t project_strip_rows(const StripInput &in, int x0, int n, int y0, int y1,
                            uint16_t *__restrict column_count,
                            uint32_t *__restrict column_mass,
                            int32_t *row_count, uint32_t *row_mass) {
  const int r = in.radius, taps = 2 * r + 1;
  uint8_t raw[kMaxTaps][kStripWidth + kMaxTaps];
  uint16_t filtered[kMaxTaps][kStripWidth];
  auto slot = [&](int y) { return (y - (y0 - r)) % taps; };
  auto fetch = [&](int y) {
    uint8_t *d = raw[slot(y)];
    strip_difference_row(in, x0 - r, n + 2 * r, y, d);
    uint16_t *f = filtered[slot(y)];
    for (int i = 0; i < n; i++) {
      uint16_t acc = 0;
      for (int k = 0; k < taps; k++)
        acc = static_cast<uint16_t>(acc + in.weights_h[k] * d[i + k]);
      f[i] = static_cast<uint16_t>((acc + 32) >> 6);
    }
  };
  for (int y = y0 - r; y < y0 + r; y++) fetch(y);
  uint32_t moving = 0;
  for (int y = y0; y < y1; y++) {
    fetch(y + r);
    const uint8_t *centre = raw[slot(y)] + r;
    uint32_t count = 0, mass = 0;
    for (int i = 0; i < n; i++) {
      uint16_t v = 0;
      for (int k = 0; k < taps; k++)
        v = static_cast<uint16_t>(v + in.weights_v[k] *
                                          filtered[slot(y - r + k)][i]);
      project(v, centre[i], in.threshold, in.raw_minimum, column_count[i],
              column_mass[i], count, mass);
    }
    if (row_count) {
      row_count[y - y0] += static_cast<int32_t>(count);
      row_mass[y - y0] += mass;
    }
    moving += count;
  }
  return moving;
}

#if defined(__AVX2__)

// Lanes K .. K + 15 of the 16-bit row whose lanes 0-15 are lo and 8-23 mid.
template <int K>
inline __m256i window(__m256i lo, __m256i mid) {
  if constexpr (K == 0)
    return lo;
  else
    return _mm256_alignr_epi8(mid, lo, 2 * K);
}

template <int R, int K = 1>
inline __m256i horizontal_taps(const __m256i *w, __m256i lo, __m256i mid,
                               __m256i acc) {
  if constexpr (K > R) {
    return acc;
  } else {
    acc = _mm256_add_epi16(
        acc,
        _mm256_mullo_epi16(w[K], _mm256_add_epi16(window<R - K>(lo, mid),
                                                  window<R + K>(lo, mid))));
    return horizontal_taps<R, K + 1>(w, lo, mid, acc);
  }
}

// The whole strip in registers: 16 columns per row, the 2R + 1 filtered
// rows and their differences kept as a sliding window.
template <int R>
uint32_t project_strip_fixed(const StripInput &in, int x0, int n, int y0,
                             int y1, uint16_t *__restrict column_count,
                             uint32_t *__restrict column_mass,
                             int32_t *row_count, uint32_t *row_mass) {
  constexpr int kTaps = 2 * R + 1;
  static_assert(kStripWidth + 2 * R <= 32, "one 32-byte load per row");
  __m256i wh[R + 1], wv[R + 1];
  for (int k = 0; k <= R; k++) {
    wh[k] = _mm256_set1_epi16(static_cast<short>(in.weights_h[R + k]));
    wv[k] = _mm256_set1_epi16(static_cast<short>(in.weights_v[R + k]));
  }
  const bool direct =
      in.gain_q8 == 256 && x0 - R >= 0 && x0 - R + 32 <= in.width;
  auto fetch = [&](int y, __m256i &filtered, __m256i &raw) {
    __m256i d;
    if (direct) {
      const ptrdiff_t row = std::clamp(y, 0, in.height - 1);
      const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i *>(
          in.cur + row * in.cur_stride + x0 - R));
      const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i *>(
          in.ref + row * in.ref_stride + x0 - R));
      d = _mm256_or_si256(_mm256_subs_epu8(a, b), _mm256_subs_epu8(b, a));
    } else {
      alignas(32) uint8_t buffer[32] = {};
      strip_difference_row(in, x0 - R, n + 2 * R, y, buffer);
      d = _mm256_load_si256(reinterpret_cast<const __m256i *>(buffer));
    }
    const __m256i lo = _mm256_cvtepu8_epi16(_mm256_castsi256_si128(d));
    const __m256i hi = _mm256_cvtepu8_epi16(_mm256_extracti128_si256(d, 1));
    const __m256i mid = _mm256_permute2x128_si256(lo, hi, 0x21);
    raw = window<R>(lo, mid);
    const __m256i acc = horizontal_taps<R>(
        wh, lo, mid, _mm256_mullo_epi16(wh[0], window<R>(lo, mid)));
    filtered =
        _mm256_srli_epi16(_mm256_add_epi16(acc, _mm256_set1_epi16(32)), 6);
  };

  __m256i filtered[kTaps], raw[kTaps];
  for (int k = 1; k < kTaps; k++) fetch(y0 - R + k - 1, filtered[k], raw[k]);
  const __m256i lanes = _mm256_cmpgt_epi16(
      _mm256_set1_epi16(static_cast<short>(n)),
      _mm256_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
  const __m256i above_minimum =
      _mm256_set1_epi16(static_cast<short>(in.threshold + 1));
  const __m256i raw_minimum = _mm256_set1_epi16(in.raw_minimum);
  __m256i counts = _mm256_setzero_si256();
  __m256i masses_lo = _mm256_setzero_si256();
  __m256i masses_hi = _mm256_setzero_si256();
  uint32_t moving = 0;
  for (int y = y0; y < y1; y++) {
    for (int k = 0; k + 1 < kTaps; k++) {
      filtered[k] = filtered[k + 1];
      raw[k] = raw[k + 1];
    }
    fetch(y + R, filtered[kTaps - 1], raw[kTaps - 1]);
    __m256i v = _mm256_mullo_epi16(wv[0], filtered[R]);
    for (int k = 1; k <= R; k++)
      v = _mm256_add_epi16(
          v, _mm256_mullo_epi16(
                 wv[k], _mm256_add_epi16(filtered[R - k], filtered[R + k])));
    // Unsigned comparisons: v > threshold, raw >= raw_minimum.
    const __m256i above = _mm256_and_si256(
        lanes, _mm256_cmpeq_epi16(_mm256_max_epu16(v, above_minimum), v));
    const __m256i moves = _mm256_and_si256(
        above,
        _mm256_cmpeq_epi16(_mm256_max_epu16(raw[R], raw_minimum), raw[R]));
    const __m256i kept = _mm256_and_si256(above, v);
    counts = _mm256_sub_epi16(counts, moves);
    const __m256i kept_lo = _mm256_cvtepu16_epi32(_mm256_castsi256_si128(kept));
    const __m256i kept_hi =
        _mm256_cvtepu16_epi32(_mm256_extracti128_si256(kept, 1));
    masses_lo = _mm256_add_epi32(masses_lo, kept_lo);
    masses_hi = _mm256_add_epi32(masses_hi, kept_hi);
    const auto count = static_cast<uint32_t>(
        __builtin_popcount(static_cast<unsigned>(_mm256_movemask_epi8(moves))) /
        2);
    moving += count;
    if (row_count) {
      const __m256i sum = _mm256_add_epi32(kept_lo, kept_hi);
      __m128i s = _mm_add_epi32(_mm256_castsi256_si128(sum),
                                _mm256_extracti128_si256(sum, 1));
      s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0x4e));
      s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0xb1));
      row_count[y - y0] += static_cast<int32_t>(count);
      row_mass[y - y0] += static_cast<uint32_t>(_mm_cvtsi128_si32(s));
    }
  }
  alignas(32) uint16_t count_lanes[16];
  alignas(32) uint32_t mass_lanes[16];
  _mm256_store_si256(reinterpret_cast<__m256i *>(count_lanes), counts);
  _mm256_store_si256(reinterpret_cast<__m256i *>(mass_lanes), masses_lo);
  _mm256_store_si256(reinterpret_cast<__m256i *>(mass_lanes + 8), masses_hi);
  for (int i = 0; i < n; i++) {
    column_count[i] = static_cast<uint16_t>(column_count[i] + count_lanes[i]);
    column_mass[i] += mass_lanes[i];
  }
  return moving;
}

#endif

}  // namespace

uint32_t project_strip(const StripInput &in, int x0, int n, int y0, int y1,
                       uint16_t *__restrict column_count,
                       uint32_t *__restrict column_mass, int32_t *row_count,
                       uint32_t *row_mass) {
#if defined(__AVX2__)
  uint32_t moving = 0;
  if (with_fixed_radius(2 * in.radius + 1, [&](auto r) {
        moving = project_strip_fixed<decltype(r)::value>(
            in, x0, n, y0, y1, column_count, column_mass, row_count, row_mass);
      }))
    return moving;
#endif
  return project_strip_rows(in, x0, n, y0, y1, column_count, column_mass,
                            row_count, row_mass);
}

const Table &table() {
  static const Table kernels = {
      moving_blocks,
      difference,
      filter_row,
      filter_column,
      threshold_and_project,
      filter_column_and_project,
      project_strip,
  };
  return kernels;
}

}  // namespace RELDISP_KERNELS_VARIANT
}  // namespace kernels
}  // namespace reldisp
