// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Chooses the kernels for the processor: AVX2 where it has it (x86-64 builds),
// the baseline otherwise.

#include "motion-kernels.hpp"

namespace reldisp {
namespace kernels {

#define RELDISP_DECLARE_VARIANT(ns)                                            \
  namespace ns {                                                               \
  bool moving_blocks(const uint8_t *, ptrdiff_t, const uint8_t *, ptrdiff_t,   \
                     uint8_t *, ptrdiff_t, int, uint16_t, uint32_t, uint32_t,  \
                     uint64_t *, int);                                         \
  void difference(const uint8_t *, const uint8_t *, uint16_t, uint8_t *, int); \
  void filter_row(const uint8_t *, const uint16_t *, int, int, uint16_t *);    \
  void filter_column(const uint16_t *const *, const uint16_t *, int, int,      \
                     uint16_t *);                                              \
  int threshold_and_project(const uint16_t *, const uint8_t *, int, uint16_t,  \
                            uint8_t, uint16_t *, uint32_t *, uint32_t *,       \
                            uint8_t *);                                        \
  int filter_column_and_project(const uint16_t *const *, const uint16_t *,     \
                                int, const uint8_t *, int, uint16_t, uint8_t,  \
                                uint16_t *, uint32_t *, uint32_t *,            \
                                uint16_t *);                                   \
  uint32_t project_strip(const StripInput &, int, int, int, int, uint16_t *,   \
                         uint32_t *, int32_t *, uint32_t *);                   \
  }

RELDISP_DECLARE_VARIANT(baseline)
#ifdef RELDISP_HAVE_AVX2_KERNELS
RELDISP_DECLARE_VARIANT(avx2)
#endif

namespace {
bool use_avx2() {
#ifdef RELDISP_HAVE_AVX2_KERNELS
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}
}  // namespace

#ifdef RELDISP_HAVE_AVX2_KERNELS
#define RELDISP_DISPATCH(call) (use_avx2() ? avx2::call : baseline::call)
#else
#define RELDISP_DISPATCH(call) (baseline::call)
#endif

bool moving_blocks(const uint8_t *cur, ptrdiff_t cur_stride, const uint8_t *ref,
                   ptrdiff_t ref_stride, uint8_t *copy, ptrdiff_t copy_stride,
                   int rows, uint16_t gain_q8, uint32_t limit,
                   uint32_t last_limit, uint64_t *bits, int width) {
  return RELDISP_DISPATCH(moving_blocks(cur, cur_stride, ref, ref_stride, copy,
                                        copy_stride, rows, gain_q8, limit,
                                        last_limit, bits, width));
}

void difference(const uint8_t *cur, const uint8_t *ref, uint16_t gain_q8,
                uint8_t *diff, int width) {
  RELDISP_DISPATCH(difference(cur, ref, gain_q8, diff, width));
}

void filter_row(const uint8_t *padded, const uint16_t *weights, int taps,
                int width, uint16_t *out) {
  RELDISP_DISPATCH(filter_row(padded, weights, taps, width, out));
}

void filter_column(const uint16_t *const *rows, const uint16_t *weights,
                   int taps, int width, uint16_t *out) {
  RELDISP_DISPATCH(filter_column(rows, weights, taps, width, out));
}

int threshold_and_project(const uint16_t *filtered, const uint8_t *raw,
                          int width, uint16_t threshold, uint8_t raw_minimum,
                          uint16_t *column_count, uint32_t *column_mass,
                          uint32_t *row_mass, uint8_t *mask) {
  return RELDISP_DISPATCH(threshold_and_project(filtered, raw, width, threshold,
                                                raw_minimum, column_count,
                                                column_mass, row_mass, mask));
}

int filter_column_and_project(const uint16_t *const *rows,
                              const uint16_t *weights, int taps,
                              const uint8_t *raw, int width, uint16_t threshold,
                              uint8_t raw_minimum, uint16_t *column_count,
                              uint32_t *column_mass, uint32_t *row_mass,
                              uint16_t *scratch) {
  return RELDISP_DISPATCH(filter_column_and_project(
      rows, weights, taps, raw, width, threshold, raw_minimum, column_count,
      column_mass, row_mass, scratch));
}

uint32_t project_strip(const StripInput &in, int x0, int n, int y0, int y1,
                       uint16_t *column_count, uint32_t *column_mass,
                       int32_t *row_count, uint32_t *row_mass) {
  return RELDISP_DISPATCH(project_strip(in, x0, n, y0, y1, column_count,
                                        column_mass, row_count, row_mass));
}

}  // namespace kernels
}  // namespace reldisp
