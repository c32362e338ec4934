// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The bodies of the motion kernels, included once per instruction set
// (motion-kernels-baseline.cpp, motion-kernels-avx2.cpp) with
// RELDISP_KERNELS_VARIANT naming the namespace; written for the vectoriser.

#include "motion-kernels.hpp"

namespace reldisp {
namespace kernels {
namespace RELDISP_KERNELS_VARIANT {

void difference_and_store(const uint8_t *__restrict cur,
                          uint8_t *__restrict ref, uint16_t gain_q8,
                          uint8_t *__restrict diff, int width) {
  if (gain_q8 == 256) {
    for (int x = 0; x < width; x++) {
      const uint8_t a = cur[x], b = ref[x];
      diff[x] = a > b ? a - b : b - a;
      ref[x] = a;
    }
    return;
  }
  // kernels::scaled() spelled out: an inline function used here would be
  // emitted with AVX2 instructions in the AVX2 build, and the linker may
  // then hand that copy to the baseline code too.
  for (int x = 0; x < width; x++) {
    const uint8_t a = cur[x];
    uint32_t b = (static_cast<uint32_t>(ref[x]) * gain_q8 + 128) >> 8;
    b = b > 255 ? 255 : b;
    diff[x] = static_cast<uint8_t>(a > b ? a - b : b - a);
    ref[x] = a;
  }
}

namespace {

// Fixed radius: the taps unroll and stay in registers, and the kernel's
// symmetry halves the multiplies.
template <int R>
void filter_row_fixed(const uint8_t *__restrict padded,
                                     const uint16_t *__restrict weights,
                                     int width, uint16_t *__restrict out) {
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

template <int R>
void filter_column_fixed(const uint16_t *const *rows,
                                        const uint16_t *__restrict weights,
                                        int width, uint16_t *__restrict out) {
  uint16_t w[R + 1];
  const uint16_t *above[R + 1], *below[R + 1];
  for (int k = 0; k <= R; k++) {
    w[k] = weights[R + k];
    above[k] = rows[R - k];
    below[k] = rows[R + k];
  }
  for (int x = 0; x < width; x++) {
    uint16_t acc = static_cast<uint16_t>(w[0] * below[0][x]);
    for (int k = 1; k <= R; k++)
      acc = static_cast<uint16_t>(acc + w[k] * (above[k][x] + below[k][x]));
    out[x] = acc;
  }
}

}  // namespace

void filter_row(const uint8_t *__restrict padded,
                const uint16_t *__restrict weights, int taps, int width,
                uint16_t *__restrict out) {
  switch (taps) {
    case 3:
      return filter_row_fixed<1>(padded, weights, width, out);
    case 5:
      return filter_row_fixed<2>(padded, weights, width, out);
    case 7:
      return filter_row_fixed<3>(padded, weights, width, out);
    case 9:
      return filter_row_fixed<4>(padded, weights, width, out);
    default:
      break;
  }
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
  switch (taps) {
    case 3:
      return filter_column_fixed<1>(rows, weights, width, out);
    case 5:
      return filter_column_fixed<2>(rows, weights, width, out);
    case 7:
      return filter_column_fixed<3>(rows, weights, width, out);
    case 9:
      return filter_column_fixed<4>(rows, weights, width, out);
    default:
      break;
  }
  const uint16_t *first = rows[0];
  const uint16_t w0 = weights[0];
  for (int x = 0; x < width; x++)
    out[x] = static_cast<uint16_t>(w0 * first[x]);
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
                          uint32_t *__restrict column_mass,
                          uint32_t *row_mass, uint8_t *__restrict mask) {
  uint32_t count = 0, mass = 0;
  for (int x = 0; x < width; x++) {
    const uint16_t v = filtered[x];
    const uint16_t above = v > threshold;
    const uint16_t moving = above & (raw[x] >= raw_minimum);
    const uint32_t kept = above ? v : 0;
    column_count[x] = static_cast<uint16_t>(column_count[x] + moving);
    column_mass[x] += kept;
    count += moving;
    mass += kept;
  }
  if (mask) {
    for (int x = 0; x < width; x++)
      mask[x] = (filtered[x] > threshold && raw[x] >= raw_minimum) ? 255 : 0;
  }
  *row_mass = mass;
  return static_cast<int>(count);
}

}  // namespace RELDISP_KERNELS_VARIANT
}  // namespace kernels
}  // namespace reldisp
