// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The bodies of the motion kernels, included once per instruction set
// (motion-kernels-baseline.cpp, motion-kernels-avx2.cpp) with
// RELDISP_KERNELS_VARIANT naming the namespace; written for the vectoriser.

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

void difference_copy_and_sum(const uint8_t *__restrict cur,
                             const uint8_t *__restrict ref, uint16_t gain_q8,
                             uint8_t *__restrict copy,
                             uint32_t *__restrict sums, int width) {
  int x = 0;
#if defined(__AVX2__)
  if (gain_q8 == 256) {
    // Byte pairs, then quads, summed in place: lane i of the result holds
    // bytes 4i .. 4i + 3, so no shuffle is needed.
    const __m256i ones8 = _mm256_set1_epi8(1);
    const __m256i ones16 = _mm256_set1_epi16(1);
    for (; x + 32 <= width; x += 32) {
      const __m256i a =
          _mm256_loadu_si256(reinterpret_cast<const __m256i *>(cur + x));
      const __m256i b =
          _mm256_loadu_si256(reinterpret_cast<const __m256i *>(ref + x));
      _mm256_storeu_si256(reinterpret_cast<__m256i *>(copy + x), a);
      const __m256i d =
          _mm256_or_si256(_mm256_subs_epu8(a, b), _mm256_subs_epu8(b, a));
      const __m256i quads =
          _mm256_madd_epi16(_mm256_maddubs_epi16(d, ones8), ones16);
      __m256i *s = reinterpret_cast<__m256i *>(sums + x / 4);
      _mm256_storeu_si256(s, _mm256_add_epi32(_mm256_loadu_si256(s), quads));
    }
  }
#endif
  if (gain_q8 == 256) {
    for (; x + 4 <= width; x += 4) {
      uint32_t s = 0;
      for (int k = 0; k < 4; k++) {
        const uint8_t a = cur[x + k], b = ref[x + k];
        s += a > b ? a - b : b - a;
        copy[x + k] = a;
      }
      sums[x / 4] += s;
    }
  } else {
    for (; x + 4 <= width; x += 4) {
      uint32_t s = 0;
      for (int k = 0; k < 4; k++) {
        s += compensated_difference(cur[x + k], ref[x + k], gain_q8);
        copy[x + k] = cur[x + k];
      }
      sums[x / 4] += s;
    }
  }
  for (; x < width; x++) {
    sums[x / 4] += compensated_difference(cur[x], ref[x], gain_q8);
    copy[x] = cur[x];
  }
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

}  // namespace RELDISP_KERNELS_VARIANT
}  // namespace kernels
}  // namespace reldisp
