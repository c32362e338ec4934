// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The pictures' evidence at a mover's extremities: the depth check inward
// of an extremity (a textured mover bears out its own disparity and
// refutes one it is not at), the band compared at an extremity, and a
// nearer mover found inside a region by its depth.

#include <glib.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "depth-check.hpp"
#include "patch-agreement.hpp"

namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 200;

// A fixed pseudo-random texture, the same wherever it is drawn.
uint8_t texture(int x, int y, int seed) {
  uint32_t h = static_cast<uint32_t>(x) * 73856093u ^
               static_cast<uint32_t>(y) * 19349663u ^
               static_cast<uint32_t>(seed) * 83492791u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<uint8_t>(40 + h % 170);
}

struct Views {
  std::vector<uint8_t> before, left, right;
  reldisp::StereoViews views;
};

// A still textured wall far away (disparity 0) and, in front of it, a
// textured bar over columns [x0, x0 + width) and rows [y0, y1) of the left
// view at disparity, absent from the reference frames: all of it moves.
void draw(Views &v, int x0, int width, int disparity, int y0 = 40,
          int y1 = 160) {
  const size_t n = static_cast<size_t>(kWidth) * kHeight;
  v.before.resize(n);
  for (int y = 0; y < kHeight; y++)
    for (int x = 0; x < kWidth; x++)
      v.before[static_cast<size_t>(y) * kWidth + x] = texture(x, y, 1);
  v.left = v.before;
  v.right = v.before;
  for (int y = y0; y < y1; y++)
    for (int u = 0; u < width; u++) {
      const uint8_t value = texture(u, y, 2);
      v.left[static_cast<size_t>(y) * kWidth + x0 + u] = value;
      v.right[static_cast<size_t>(y) * kWidth + x0 - disparity + u] = value;
    }
  const ReldispPlane l{v.left.data(), kWidth, kHeight, kWidth};
  const ReldispPlane r{v.right.data(), kWidth, kHeight, kWidth};
  const reldisp::FramePair ml{v.left.data(), kWidth, v.before.data(),
                              kWidth,        kWidth, kHeight};
  const reldisp::FramePair mr{v.right.data(), kWidth, v.before.data(),
                              kWidth,         kWidth, kHeight};
  v.views = reldisp::StereoViews{l, r, {ml, mr}};
}

// Another textured bar drawn into v's views over left columns [x0, x1)
// and rows [y0, y1) at disparity d, in front of what draw() drew.
void put_bar(Views &v, int x0, int x1, int y0, int y1, int d, int seed) {
  for (int y = y0; y < y1; y++)
    for (int x = x0; x < x1; x++) {
      const uint8_t value = texture(x, y, seed);
      v.left[static_cast<size_t>(y) * kWidth + x] = value;
      v.right[static_cast<size_t>(y) * kWidth + x - d] = value;
    }
}

ReldispRegion region(double x0, double x1) {
  ReldispRegion g = {};
  g.x0 = x0;
  g.x1 = x1;
  g.y0 = 40;
  g.y1 = 160;
  g.object = -1;
  return g;
}

void test_refutes_only_other_depths() {
  Views v;
  draw(v, 150, 50, 10);
  reldisp::DepthCheck check;
  const double thresholds[2] = {4.0, 4.0};
  check.prepare(v.views, thresholds, reldisp::DepthSearch{-32.0, 160.0, 0.0});
  const ReldispRegion left = region(150, 200), right = region(140, 190);
  for (int side = 0; side < 2; side++) {
    // At its own disparity, in either view and at either extremity.
    g_assert_false(check.contradicts(RELDISP_CAMERA_LEFT, side, left, 10.0));
    g_assert_false(check.contradicts(RELDISP_CAMERA_RIGHT, side, right, 10.0));
    // Within the reduced match's own error.
    g_assert_false(check.contradicts(RELDISP_CAMERA_LEFT, side, left, 11.5));
    // Two movers' edges paired: far from where the bar is.
    g_assert_true(check.contradicts(RELDISP_CAMERA_LEFT, side, left, 30.0));
    g_assert_true(check.contradicts(RELDISP_CAMERA_RIGHT, side, right, 30.0));
    g_assert_true(check.contradicts(RELDISP_CAMERA_LEFT, side, left, -4.0));
  }
}

// One check prepared frame after frame reads each frame's pictures, not
// what it read of the one before.
void test_each_frame_read_anew() {
  reldisp::DepthCheck check;
  const double thresholds[2] = {4.0, 4.0};
  const ReldispRegion left = region(150, 200);
  Views near_frame;
  draw(near_frame, 150, 50, 10);
  check.prepare(near_frame.views, thresholds,
                reldisp::DepthSearch{-32.0, 160.0, 0.0});
  g_assert_true(check.contradicts(RELDISP_CAMERA_LEFT, 0, left, 30.0));
  Views far_frame;
  draw(far_frame, 150, 50, 30);
  check.prepare(far_frame.views, thresholds,
                reldisp::DepthSearch{-32.0, 160.0, 0.0});
  g_assert_false(check.contradicts(RELDISP_CAMERA_LEFT, 0, left, 30.0));
  g_assert_true(check.contradicts(RELDISP_CAMERA_LEFT, 0, left, 10.0));
}

// Without views prepared, or with a region too narrow for a strip, the
// check has no evidence and refutes nothing.
void test_no_evidence_refutes_nothing() {
  reldisp::DepthCheck unprepared;
  g_assert_false(
      unprepared.contradicts(RELDISP_CAMERA_LEFT, 0, region(150, 200), 30.0));
  Views v;
  draw(v, 150, 6, 10);
  reldisp::DepthCheck check;
  const double thresholds[2] = {4.0, 4.0};
  check.prepare(v.views, thresholds, reldisp::DepthSearch{-32.0, 160.0, 0.0});
  g_assert_false(
      check.contradicts(RELDISP_CAMERA_LEFT, 0, region(150, 156), 30.0));
}

// What the strips say of one pair of two: a textured mover bears out its
// own disparity, doubts another, and a mover too narrow for a strip tells
// nothing.  A texture that repeats fits as well a period away, so it
// bears out no disparity, though it contradicts none near its own.
void test_support_of_a_pair() {
  using Support = reldisp::DepthCheck::Support;
  const double thresholds[2] = {4.0, 4.0};
  const reldisp::DepthSearch search{-32.0, 160.0, 0.0};
  Views v;
  draw(v, 150, 50, 10);
  reldisp::DepthCheck check;
  check.prepare(v.views, thresholds, search);
  const ReldispRegion left = region(150, 200), right = region(140, 190);
  for (int side = 0; side < 2; side++) {
    g_assert_true(check.support(RELDISP_CAMERA_LEFT, side, left, 10.0) ==
                  Support::kBorne);
    g_assert_true(check.support(RELDISP_CAMERA_RIGHT, side, right, 10.0) ==
                  Support::kBorne);
    g_assert_true(check.support(RELDISP_CAMERA_LEFT, side, left, 30.0) ==
                  Support::kDoubted);
  }
  Views narrow;
  draw(narrow, 150, 6, 10);
  reldisp::DepthCheck narrow_check;
  narrow_check.prepare(narrow.views, thresholds, search);
  g_assert_true(narrow_check.support(RELDISP_CAMERA_LEFT, 0, region(150, 156),
                                     10.0) == Support::kUntold);
  // Stripes 12 px apart (6 reduced px), and a box that ends among them
  // (as one view's region ends along a tape): at 10 and at 22 alike.
  Views striped;
  draw(striped, 150, 50, 10);
  for (int y = 40; y < 160; y++)
    for (int u = 0; u < 50; u++) {
      const uint8_t value = texture(u % 12, y, 3);
      striped.left[static_cast<size_t>(y) * kWidth + 150 + u] = value;
      striped.right[static_cast<size_t>(y) * kWidth + 140 + u] = value;
    }
  reldisp::DepthCheck striped_check;
  striped_check.prepare(striped.views, thresholds, search);
  const ReldispRegion among = region(170, 200);
  g_assert_true(striped_check.support(RELDISP_CAMERA_LEFT, 0, among, 10.0) ==
                Support::kDoubted);
  g_assert_true(striped_check.support(RELDISP_CAMERA_LEFT, 0, among, 22.0) ==
                Support::kDoubted);
  g_assert_false(
      striped_check.contradicts(RELDISP_CAMERA_LEFT, 0, among, 10.0));
}

// Two disparities a pair's agreement (15 % of a large one) takes in
// together are still told apart by the strips, each within 3 px.
void test_prefers_the_nearer_depth() {
  using Support = reldisp::DepthCheck::Support;
  Views v;
  draw(v, 150, 50, 30);
  reldisp::DepthCheck check;
  const double thresholds[2] = {4.0, 4.0};
  check.prepare(v.views, thresholds, reldisp::DepthSearch{-32.0, 160.0, 0.0});
  const ReldispRegion left = region(150, 200);
  for (int side = 0; side < 2; side++) {
    // 34 px is within the agreement of 30 (2.5 reduced px of 17): borne
    // out as well.
    g_assert_true(check.support(RELDISP_CAMERA_LEFT, side, left, 34.0) ==
                  Support::kBorne);
    g_assert_cmpint(check.prefers(RELDISP_CAMERA_LEFT, side, left, 30.0, 34.0),
                    ==, 1);
    g_assert_cmpint(check.prefers(RELDISP_CAMERA_LEFT, side, left, 34.0, 30.0),
                    ==, -1);
  }
}

// A box taller than the mover at its extremity (an arm swinging beside a
// head and legs that reach less far): on the box's other rows the band
// shows the wall, at another disparity.  Only the rows on which the band
// moves are compared, and there the edge is one edge seen twice.
void test_extremity_band_rows_that_move() {
  // What the matching takes for one edge seen twice.
  constexpr double kConfirmed = 0.65;
  Views v;
  draw(v, 150, 50, 20, 110, 160);
  for (int side = 0; side < 2; side++) {
    const double left_x = side == 0 ? 150.0 : 200.0;
    v.views.moving_level = 0.0;
    const reldisp::Agreement every_row = reldisp::extremity_agreement(
        v.views, side, left_x, left_x - 20.0, 40.0, 160.0, 0.0);
    v.views.moving_level = 4.0;
    const reldisp::Agreement moving_rows = reldisp::extremity_agreement(
        v.views, side, left_x, left_x - 20.0, 40.0, 160.0, 0.0);
    g_test_message("side %d: every row %.3f, the rows that move %.3f", side,
                   every_row.correlation, moving_rows.correlation);
    // The 4 px of the band outside the mover show the wall in both views.
    g_assert_cmpfloat(every_row.correlation, <, kConfirmed);
    g_assert_cmpfloat(moving_rows.correlation, >=, kConfirmed);
    g_assert_cmpint(moving_rows.shift, ==, 0);
  }
  // Too few rows move: every row of the box is compared, as before.
  draw(v, 150, 50, 20, 100, 102);
  v.views.moving_level = 4.0;
  const reldisp::Agreement few =
      reldisp::extremity_agreement(v.views, 0, 150.0, 130.0, 40.0, 160.0, 0.0);
  v.views.moving_level = 0.0;
  const reldisp::Agreement all =
      reldisp::extremity_agreement(v.views, 0, 150.0, 130.0, 40.0, 160.0, 0.0);
  g_assert_cmpfloat(few.correlation, ==, all.correlation);
}

// A tape crossing the mover's edge at another disparity, as contrasty as
// such a tape is: its stripes outweigh the mover's own edge on the rows
// the band compares, unless the rows a camera found a band on are left out.
void test_extremity_band_rows_of_a_tape() {
  constexpr double kConfirmed = 0.65;
  constexpr int kTapeTop = 120, kTapeBottom = 140, kTapeDisparity = 4;
  Views v;
  draw(v, 150, 50, 20);
  v.views.moving_level = 4.0;
  // What the mover's edges show with no tape.
  double alone[2];
  for (int side = 0; side < 2; side++) {
    const double left_x = side == 0 ? 150.0 : 200.0;
    alone[side] = reldisp::extremity_agreement(v.views, side, left_x,
                                               left_x - 20.0, 40.0, 160.0, 0.0)
                      .correlation;
  }
  for (int y = kTapeTop; y < kTapeBottom; y++)
    for (int x = 0; x + kTapeDisparity < kWidth; x++) {
      const uint8_t stripe = (x / 3) % 2 ? 250 : 5;
      v.left[static_cast<size_t>(y) * kWidth + x + kTapeDisparity] = stripe;
      v.right[static_cast<size_t>(y) * kWidth + x] = stripe;
    }
  // Each camera's band: the blocks of the tape's rows, the width across.
  constexpr int kBlock = 4;
  constexpr int kBlocksX = kWidth / kBlock, kBlocksY = kHeight / kBlock;
  constexpr int kWords = (kBlocksX + 63) / 64;
  std::vector<uint64_t> bits(static_cast<size_t>(kBlocksY) * kWords, 0);
  for (int by = kTapeTop / kBlock; by < kTapeBottom / kBlock; by++)
    for (int bx = 0; bx < kBlocksX; bx++)
      bits[static_cast<size_t>(by) * kWords + bx / 64] |= uint64_t{1}
                                                          << (bx % 64);
  for (int side = 0; side < 2; side++) {
    const double left_x = side == 0 ? 150.0 : 200.0;
    v.views.bands[0] = v.views.bands[1] = reldisp::BandBlocks{};
    const reldisp::Agreement with_tape = reldisp::extremity_agreement(
        v.views, side, left_x, left_x - 20.0, 40.0, 160.0, 0.0);
    for (reldisp::BandBlocks &b : v.views.bands)
      b = reldisp::BandBlocks{bits.data(), kWords, kBlocksX, kBlocksY, kBlock};
    const reldisp::Agreement without_tape = reldisp::extremity_agreement(
        v.views, side, left_x, left_x - 20.0, 40.0, 160.0, 0.0);
    g_test_message(
        "side %d: no tape %.3f, the tape's rows in %.3f, left "
        "out %.3f",
        side, alone[side], with_tape.correlation, without_tape.correlation);
    g_assert_cmpfloat(with_tape.correlation, <, kConfirmed);
    g_assert_cmpfloat(without_tape.correlation, >=, kConfirmed);
    g_assert_cmpint(without_tape.shift, ==, 0);
    g_assert_cmpfloat(std::fabs(without_tape.correlation - alone[side]), <,
                      0.1);
  }
}

// A near bar in front of a far one that sticks out beside it on both
// sides: the region's extremities are the far bar's, the strips find the
// near one at its own depth between two runs at the far one's, and the
// pictures fit at the near one's edges.
void test_runs_inside() {
  constexpr int kFar = 6, kNear = 20, kNearX0 = 130, kNearX1 = 190;
  Views v;
  draw(v, 60, 200, kFar);
  put_bar(v, kNearX0, kNearX1, 40, 160, kNear, 3);
  reldisp::DepthCheck check;
  const double thresholds[2] = {4.0, 4.0};
  check.prepare(v.views, thresholds, reldisp::DepthSearch{-32.0, 160.0, 0.0});
  const std::vector<reldisp::DepthCheck::Run> runs =
      check.runs(region(60, 260), 4);
  int near = 0, far_before = 0, far_after = 0;
  for (const reldisp::DepthCheck::Run &run : runs) {
    g_test_message("run %.0f-%.0f (out to %.0f-%.0f) at %.1f px, %d strips",
                   run.x0, run.x1, run.outer0, run.outer1, run.disparity,
                   run.strips);
    g_assert_cmpfloat(run.outer0, <=, run.x0);
    g_assert_cmpfloat(run.outer1, >=, run.x1);
    // To the reduced match's pixel (2 px here), and within a strip (8 px)
    // of the bars' edges.
    if (std::fabs(run.disparity - kNear) <= 2.0) {
      near++;
      g_assert_cmpfloat(std::fabs(run.x0 - kNearX0), <=, 8.0);
      g_assert_cmpfloat(std::fabs(run.x1 - kNearX1), <=, 8.0);
    } else {
      g_assert_cmpfloat(std::fabs(run.disparity - kFar), <=, 2.0);
      far_before += run.x1 <= kNearX0 + 8;
      far_after += run.x0 >= kNearX1 - 8;
    }
  }
  g_assert_cmpint(near, ==, 1);
  g_assert_cmpint(far_before, ==, 1);
  g_assert_cmpint(far_after, ==, 1);
  for (int side = 0; side < 2; side++) {
    const double x = side == 0 ? kNearX0 : kNearX1;
    const reldisp::Agreement a = reldisp::extremity_agreement(
        v.views, side, x, x - kNear, 40.0, 160.0, 0.0);
    g_assert_cmpfloat(a.correlation, >=, 0.65);
    g_assert_cmpint(a.shift, ==, 0);
  }
  // The far bar alone: one run at its depth, across it.
  Views far;
  draw(far, 60, 200, kFar);
  check.prepare(far.views, thresholds, reldisp::DepthSearch{-32.0, 160.0, 0.0});
  const std::vector<reldisp::DepthCheck::Run> alone =
      check.runs(region(60, 260), 4);
  g_assert_cmpuint(alone.size(), ==, 1);
  g_assert_cmpfloat(std::fabs(alone[0].disparity - kFar), <=, 2.0);
  g_assert_cmpfloat(alone[0].x1 - alone[0].x0, >=, 150.0);
  // Nothing that moves: no run.
  Views still;
  draw(still, 60, 200, kFar);
  still.views.motion[0] = reldisp::FramePair{still.before.data(),
                                             kWidth,
                                             still.before.data(),
                                             kWidth,
                                             kWidth,
                                             kHeight};
  still.views.motion[1] = still.views.motion[0];
  check.prepare(still.views, thresholds,
                reldisp::DepthSearch{-32.0, 160.0, 0.0});
  g_assert_true(check.runs(region(60, 260), 4).empty());
}

// A short near mover (a hand, 24 rows) between two far ones that span
// the region's 200 rows: on the rows a region's strips are first sampled
// at, its strips have too few moving samples to tell; sampled again over
// more rows, they find it at its own depth.
void test_runs_short_mover_in_tall_region() {
  constexpr int kFar = 6, kNear = 20, kNearX0 = 130, kNearX1 = 190;
  constexpr int kHandY0 = 90, kHandY1 = 114;
  Views v;
  draw(v, 60, 60, kFar, 0, kHeight);
  put_bar(v, 200, 260, 0, kHeight, kFar, 4);
  put_bar(v, kNearX0, kNearX1, kHandY0, kHandY1, kNear, 3);
  reldisp::DepthCheck check;
  const double thresholds[2] = {4.0, 4.0};
  check.prepare(v.views, thresholds, reldisp::DepthSearch{-32.0, 160.0, 0.0});
  ReldispRegion tall = region(60, 260);
  tall.y0 = 0;
  tall.y1 = kHeight;
  int near = 0;
  for (const reldisp::DepthCheck::Run &run : check.runs(tall, 4)) {
    g_test_message("run %.0f-%.0f at %.1f px, %d strips", run.x0, run.x1,
                   run.disparity, run.strips);
    if (std::fabs(run.disparity - kNear) > 2.0) continue;
    near++;
    g_assert_cmpfloat(std::fabs(run.x0 - kNearX0), <=, 8.0);
    g_assert_cmpfloat(std::fabs(run.x1 - kNearX1), <=, 8.0);
  }
  g_assert_cmpint(near, ==, 1);
}

}  // namespace

int main(int argc, char **argv) {
  g_test_init(&argc, &argv, nullptr);
  g_test_add_func("/depth-check/refutes-only-other-depths",
                  test_refutes_only_other_depths);
  g_test_add_func("/depth-check/each-frame-read-anew",
                  test_each_frame_read_anew);
  g_test_add_func("/depth-check/no-evidence-refutes-nothing",
                  test_no_evidence_refutes_nothing);
  g_test_add_func("/depth-check/extremity-band-rows-that-move",
                  test_extremity_band_rows_that_move);
  g_test_add_func("/depth-check/extremity-band-rows-of-a-tape",
                  test_extremity_band_rows_of_a_tape);
  g_test_add_func("/depth-check/support-of-a-pair", test_support_of_a_pair);
  g_test_add_func("/depth-check/prefers-the-nearer-depth",
                  test_prefers_the_nearer_depth);
  g_test_add_func("/depth-check/runs-inside", test_runs_inside);
  g_test_add_func("/depth-check/runs-short-mover-in-tall-region",
                  test_runs_short_mover_in_tall_region);
  return g_test_run();
}
