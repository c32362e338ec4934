// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The kernels against the motion pass's definition written out pixel by
// pixel, in both instruction sets.  The strip kernel: every radius, strips
// at the frame's edges and narrower than a full strip, with and without
// gain.  The coarse pass: widths around the vector and chunk sizes, partial
// blocks, one to four rows, gain, with and without the copy.

#include <glib.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

#include "camera-motion.hpp"
#include "motion-kernels.hpp"

namespace reldisp {
namespace kernels {
namespace baseline {
uint32_t project_strip(const StripInput &, int, int, int, int, uint16_t *,
                       uint32_t *, int32_t *, uint32_t *);
bool moving_blocks(const uint8_t *, ptrdiff_t, const uint8_t *, ptrdiff_t,
                   uint8_t *, ptrdiff_t, int, uint16_t, uint32_t, uint32_t,
                   uint64_t *, int);
}  // namespace baseline
}  // namespace kernels
}  // namespace reldisp

namespace {

using reldisp::kernels::StripInput;

struct Projection {
  std::vector<uint16_t> column_count;
  std::vector<uint32_t> column_mass;
  std::vector<int32_t> row_count;
  std::vector<uint32_t> row_mass;
  uint32_t moving = 0;
};

// The definition: the difference with the edge pixels repeated, filtered
// along rows to 1/4 grey level, then along columns, thresholded.
Projection reference(const StripInput &in, int x0, int n, int y0, int y1) {
  const int r = in.radius, taps = 2 * r + 1;
  auto difference = [&](int x, int y) {
    x = std::clamp(x, 0, in.width - 1);
    y = std::clamp(y, 0, in.height - 1);
    const int a = in.cur[y * in.cur_stride + x];
    const int b =
        std::min(255, (in.ref[y * in.ref_stride + x] * in.gain_q8 + 128) >> 8);
    return a > b ? a - b : b - a;
  };
  auto along_row = [&](int x, int y) {
    int acc = 0;
    for (int k = 0; k < taps; k++)
      acc += in.weights_h[k] * difference(x - r + k, y);
    return (acc + 32) >> 6;
  };
  Projection p;
  p.column_count.assign(n, 0);
  p.column_mass.assign(n, 0);
  p.row_count.assign(y1 - y0, 0);
  p.row_mass.assign(y1 - y0, 0);
  for (int y = y0; y < y1; y++)
    for (int i = 0; i < n; i++) {
      int v = 0;
      for (int k = 0; k < taps; k++)
        v += in.weights_v[k] * along_row(x0 + i, y - r + k);
      if (v <= in.threshold) continue;
      p.column_mass[i] += v;
      p.row_mass[y - y0] += v;
      if (difference(x0 + i, y) >= in.raw_minimum) {
        p.column_count[i]++;
        p.row_count[y - y0]++;
        p.moving++;
      }
    }
  return p;
}

template <typename Kernel>
Projection run(Kernel kernel, const StripInput &in, int x0, int n, int y0,
               int y1) {
  Projection p;
  // Added to, not written: start from known values.
  p.column_count.assign(n, 3);
  p.column_mass.assign(n, 5);
  p.row_count.assign(y1 - y0, 7);
  p.row_mass.assign(y1 - y0, 11);
  p.moving =
      kernel(in, x0, n, y0, y1, p.column_count.data(), p.column_mass.data(),
             p.row_count.data(), p.row_mass.data());
  for (auto &c : p.column_count) c -= 3;
  for (auto &m : p.column_mass) m -= 5;
  for (auto &c : p.row_count) c -= 7;
  for (auto &m : p.row_mass) m -= 11;
  return p;
}

void expect_equal(const Projection &got, const Projection &want) {
  g_assert_cmpuint(got.moving, ==, want.moving);
  for (size_t i = 0; i < want.column_count.size(); i++) {
    g_assert_cmpuint(got.column_count[i], ==, want.column_count[i]);
    g_assert_cmpuint(got.column_mass[i], ==, want.column_mass[i]);
  }
  for (size_t i = 0; i < want.row_count.size(); i++) {
    g_assert_cmpint(got.row_count[i], ==, want.row_count[i]);
    g_assert_cmpuint(got.row_mass[i], ==, want.row_mass[i]);
  }
}

void test_strip_matches_definition() {
  const int width = 61, height = 47, stride = 64;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> level(0, 255), step(-40, 40);
  std::vector<uint8_t> cur(stride * height), ref(stride * height);
  // A smooth reference and a frame that differs from it in patches, so
  // that the threshold falls inside the filtered values.
  for (int y = 0; y < height; y++)
    for (int x = 0; x < width; x++) {
      ref[y * stride + x] = static_cast<uint8_t>((x * 3 + y * 5) % 256);
      const bool patch = ((x / 7) + (y / 5)) % 3 == 0;
      const int v = ref[y * stride + x] + (patch ? step(rng) : step(rng) / 8);
      cur[y * stride + x] = static_cast<uint8_t>(std::clamp(v, 0, 255));
    }
  int checked = 0, with_moving = 0;
  for (double sigma : {0.0, 0.5, 1.0, 1.5, 2.0, 3.0}) {
    const std::vector<uint16_t> wh =
        reldisp::filter_weights(sigma, reldisp::kHorizontalWeightSum);
    const std::vector<uint16_t> wv =
        reldisp::filter_weights(sigma, reldisp::kVerticalWeightSum);
    for (uint16_t gain : {256, 230, 300}) {
      StripInput in{cur.data(),
                    stride,
                    ref.data(),
                    stride,
                    width,
                    height,
                    gain,
                    wh.data(),
                    wv.data(),
                    reldisp::filter_radius(sigma),
                    static_cast<uint16_t>(6 * 256),
                    7};
      // At the left edge, inside, at the right edge, narrow, whole height.
      const int strips[][4] = {{0, 16, 0, height},   {3, 16, 5, 30},
                               {20, 16, 0, 12},      {45, 16, 10, height},
                               {50, 11, 40, height}, {30, 1, 0, height},
                               {12, 16, 20, 21}};
      for (const auto &s : strips) {
        const Projection want = reference(in, s[0], s[1], s[2], s[3]);
        expect_equal(run(reldisp::kernels::best_kernels().project_strip, in,
                         s[0], s[1], s[2], s[3]),
                     want);
        expect_equal(run(reldisp::kernels::baseline_kernels().project_strip, in,
                         s[0], s[1], s[2], s[3]),
                     want);
        checked++;
        with_moving += want.moving > 0;
      }
    }
  }
  g_assert_cmpint(checked, ==, 6 * 3 * 7);
  // The comparison means something only if strips do have moving pixels.
  g_assert_cmpint(with_moving, >, checked / 2);
}

// Which blocks of one row of blocks move, by the definition.
std::vector<uint64_t> moving_blocks_reference(const std::vector<uint8_t> &cur,
                                              const std::vector<uint8_t> &ref,
                                              int stride, int rows, int width,
                                              uint16_t gain, uint32_t limit,
                                              uint32_t last_limit) {
  const int blocks = (width + 3) / 4;
  std::vector<uint64_t> bits((blocks + 63) / 64, 0);
  for (int b = 0; b < blocks; b++) {
    const int x1 = std::min(width, 4 * b + 4);
    uint32_t sum = 0;
    for (int y = 0; y < rows; y++)
      for (int x = 4 * b; x < x1; x++) {
        const int scaled = reldisp::kernels::scaled(ref[y * stride + x], gain);
        sum += std::abs(cur[y * stride + x] - scaled);
      }
    if (sum > (x1 - 4 * b == 4 ? limit : last_limit))
      bits[b / 64] |= uint64_t{1} << (b % 64);
  }
  return bits;
}

void test_moving_blocks_match_definition() {
  using Kernel = reldisp::kernels::MovingBlocks *;
  const Kernel kernels[] = {reldisp::kernels::best_kernels().moving_blocks,
                            reldisp::kernels::baseline_kernels().moving_blocks};
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> level(0, 255), step(-30, 30);
  int checked = 0, some_moving = 0, some_still = 0;
  for (int width : {1, 3, 4, 31, 32, 33, 63, 64, 100, 1024, 1057, 2100}) {
    const int stride = width + 13, height = 4;
    std::vector<uint8_t> cur(stride * height), ref(stride * height);
    for (int y = 0; y < height; y++)
      for (int x = 0; x < width; x++) {
        ref[y * stride + x] = static_cast<uint8_t>(level(rng));
        // Patches that move a lot, the rest a little.
        const bool patch = (x / 9) % 3 == 0;
        const int v = ref[y * stride + x] + (patch ? step(rng) : step(rng) / 6);
        cur[y * stride + x] = static_cast<uint8_t>(std::clamp(v, 0, 255));
      }
    for (int rows = 1; rows <= 4; rows++) {
      for (uint16_t gain : {256, 240, 275}) {
        const uint32_t limit = 40 * rows, last_limit = 10 * rows * (width % 4);
        const std::vector<uint64_t> want = moving_blocks_reference(
            cur, ref, stride, rows, width, gain, limit, last_limit);
        bool any = false;
        for (uint64_t word : want) any |= word != 0;
        for (Kernel kernel : kernels) {
          for (bool copy : {false, true}) {
            // Stale bits and copy bytes beyond what must be written.
            std::vector<uint64_t> bits(want.size() + 1, ~uint64_t{0});
            std::vector<uint8_t> copied(stride * height, 0xee);
            const bool moves =
                kernel(cur.data(), stride, ref.data(), stride,
                       copy ? copied.data() : nullptr, stride, rows, gain,
                       limit, last_limit, bits.data(), width);
            g_assert_cmpint(moves, ==, any);
            for (size_t i = 0; i < want.size(); i++)
              g_assert_cmpuint(bits[i], ==, want[i]);
            g_assert_cmpuint(bits[want.size()], ==, ~uint64_t{0});
            for (int y = 0; y < height; y++)
              for (int x = 0; x < stride; x++)
                g_assert_cmpint(
                    copied[y * stride + x], ==,
                    copy && y < rows && x < width ? cur[y * stride + x] : 0xee);
            checked++;
          }
        }
        some_moving += any;
        for (size_t b = 0; b < static_cast<size_t>((width + 3) / 4); b++)
          some_still += !((want[b / 64] >> (b % 64)) & 1);
      }
    }
  }
  g_assert_cmpint(checked, ==, 12 * 4 * 3 * 2 * 2);
  // Both answers occur, so the comparisons above mean something.
  g_assert_cmpint(some_moving, >, 100);
  g_assert_cmpint(some_still, >, 1000);
}

}  // namespace

int main(int argc, char **argv) {
  g_test_init(&argc, &argv, nullptr);
  g_test_add_func("/kernels/strip-matches-definition",
                  test_strip_matches_definition);
  g_test_add_func("/kernels/moving-blocks-match-definition",
                  test_moving_blocks_match_definition);
  return g_test_run();
}
