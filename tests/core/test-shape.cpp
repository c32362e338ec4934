// SPDX-License-Identifier: LGPL-2.1-or-later
//
// A mover narrower than the extremity band (the crowd's far waving arm)
// measured by the shape of its motion: a thin diagonal bar swung over a
// textured wall, drawn at sub-pixel disparities, its motion in the two
// views compared whole.

#include <glib.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "objects.hpp"
#include "patch-agreement.hpp"
#include "reldisp-core.h"

namespace {

constexpr int kWidth = 160, kHeight = 64;
// The bar: its centre line from (x, kTop) to (x + kRun, kBottom), kThick px
// across, brighter than the wall by kContrast grey levels on average.
constexpr double kTop = 16.0, kBottom = 44.0, kRun = 6.0, kThick = 3.0;
constexpr double kContrast = 30.0;
// Where the left view's bar is in the reference frame, and how far it
// swings by the current one (px right, px down at its foot).
constexpr double kBarX = 80.0, kSwing = 2.0;
// What the found disparity may be off by: the crowd's arm read within
// 0.2 px of its truth wherever its shape fit well.
constexpr double kTolerance = 0.3;
// The least agreement of one shape seen twice, as the core takes it.
constexpr double kOneShape = 0.7;

double wall(double x, double y) {
  return 120.0 + 25.0 * std::sin(0.53 * x + 0.11 * y) +
         15.0 * std::sin(1.21 * x - 0.37 * y);
}

// Whether point (x, y) lies on the bar, its line leaning by lean px more
// over its height.
bool on_bar(double x, double y, double bar_x, double lean) {
  if (y < kTop || y >= kBottom) return false;
  const double along = (y - kTop) / (kBottom - kTop);
  const double centre = bar_x + (kRun + lean) * along;
  return std::fabs(x - centre) < 0.5 * kThick;
}

// A view with the bar at bar_x (its top), 4x4 samples a pixel so that
// sub-pixel places show; the wall lies at disparity 0, seen alike.
std::vector<uint8_t> draw(double bar_x, double lean) {
  std::vector<uint8_t> out(static_cast<size_t>(kWidth) * kHeight);
  for (int y = 0; y < kHeight; y++)
    for (int x = 0; x < kWidth; x++) {
      double sum = 0.0;
      for (int v = 0; v < 4; v++)
        for (int u = 0; u < 4; u++) {
          const double sx = x + (u + 0.5) / 4.0, sy = y + (v + 0.5) / 4.0;
          const double base = wall(sx, sy);
          sum += on_bar(sx, sy, bar_x, lean)
                     ? base + kContrast + 10.0 * std::sin(0.9 * sy)
                     : base;
        }
      out[static_cast<size_t>(y) * kWidth + x] =
          static_cast<uint8_t>(std::clamp(std::lround(sum / 16.0), 0L, 255L));
    }
  return out;
}

// The two views' reference and current frames of the bar at disparity d;
// the right view's bar swings by right_lean at its foot instead of the
// left view's kSwing (another shape where it differs).
struct Views {
  std::vector<uint8_t> left_ref, left_cur, right_ref, right_cur;
  Views(double d, double right_lean)
      : left_ref(draw(kBarX, 0.0)),
        left_cur(draw(kBarX, kSwing)),
        right_ref(draw(kBarX - d, 0.0)),
        right_cur(draw(kBarX - d, right_lean)) {}
  reldisp::StereoViews stereo() const {
    return {
        {left_cur.data(), kWidth, kHeight, kWidth},
        {right_cur.data(), kWidth, kHeight, kWidth},
        {{left_cur.data(), kWidth, left_ref.data(), kWidth, kWidth, kHeight},
         {right_cur.data(), kWidth, right_ref.data(), kWidth, kWidth,
          kHeight}}};
  }
};

// The box of the bar's motion in a view whose bar starts at bar_x.
ReldispCameraMotion motion_box(double bar_x) {
  ReldispCameraMotion m{};
  m.motion = 1;
  m.x0 = std::floor(bar_x - 0.5 * kThick);
  m.x1 = std::ceil(bar_x + kRun + kSwing + 0.5 * kThick);
  m.y0 = kTop;
  m.y1 = kBottom;
  return m;
}

// The object of the bar's two boxes, its pairs read misplaced by misread
// px (as the threshold places a faint edge).
ReldispObject bar_object(double d, double misread) {
  ReldispObject o{};
  o.left = motion_box(kBarX);
  o.right = motion_box(kBarX - d);
  o.right.x0 -= misread;
  o.leftmost_disparity = o.left.x0 - o.right.x0;
  o.rightmost_disparity = o.left.x1 - o.right.x1;
  o.leftmost_valid = o.rightmost_valid = 1;
  return o;
}

ReldispParams default_params() {
  ReldispParams p;
  reldisp_params_init_defaults(&p);
  return p;
}

// At every sub-pixel disparity, from a guess 1.6 px off, the bar's
// motion fits best at its own disparity.
void test_shape_at_disparity() {
  for (double d = 4.6; d <= 6.45; d += 0.3) {
    const Views views(d, kSwing);
    ReldispRegion box{};
    const ReldispCameraMotion m = motion_box(kBarX);
    box.x0 = m.x0;
    box.x1 = m.x1;
    box.y0 = m.y0;
    box.y1 = m.y1;
    const double guess = d + 1.6;
    const reldisp::Agreement a =
        reldisp::shape_agreement(views.stereo(), box, guess, 0.0);
    g_assert_true(std::isfinite(a.correlation));
    const double found = std::lround(guess) - a.peak;
    g_test_message("d %.2f: correlation %.2f, found %.2f", d, a.correlation,
                   found);
    g_assert_cmpfloat(a.correlation, >=, kOneShape);
    g_assert_cmpfloat(std::fabs(found - d), <=, kTolerance);
  }
}

// A narrow mover's pairs, misread by 1.5 px, stand at its shape's
// disparity; where the right view's motion is another shape (the bar
// swung the other way), or a view's box is cut by a side of the picture,
// neither stands.
void test_narrow_pairs_from_shape() {
  const ReldispParams p = default_params();
  constexpr double kDisparity = 5.5, kMisread = 1.5;
  {
    const Views views(kDisparity, kSwing);
    const reldisp::StereoViews stereo = views.stereo();
    ReldispObject o = bar_object(kDisparity, kMisread);
    g_assert_cmpfloat(o.left.x1 - o.left.x0, <, reldisp::kExtremityBand);
    const double evidence =
        reldisp::confirm_extremity_pairs(p, kWidth, &stereo, o);
    g_test_message("same shape: pairs %.2f (%d) and %.2f (%d), evidence %.2f",
                   o.leftmost_disparity, o.leftmost_valid,
                   o.rightmost_disparity, o.rightmost_valid, evidence);
    g_assert_true(o.leftmost_valid && o.rightmost_valid);
    g_assert_cmpfloat(std::fabs(o.leftmost_disparity - kDisparity), <=,
                      kTolerance);
    g_assert_cmpfloat(std::fabs(o.rightmost_disparity - kDisparity), <=,
                      kTolerance);
    g_assert_cmpfloat(evidence, >=, kOneShape);

    ReldispObject cut = bar_object(kDisparity, kMisread);
    cut.right.left_at_border = 1;
    cut.leftmost_valid = 0;
    g_assert_cmpfloat(reldisp::confirm_extremity_pairs(p, kWidth, &stereo, cut),
                      ==, 0.0);
    g_assert_false(cut.valid);
  }
  const Views other(kDisparity, -kSwing);
  const reldisp::StereoViews stereo = other.stereo();
  ReldispObject o = bar_object(kDisparity, kMisread);
  const double evidence =
      reldisp::confirm_extremity_pairs(p, kWidth, &stereo, o);
  g_test_message("other shape: pairs %.2f (%d) and %.2f (%d), evidence %.2f",
                 o.leftmost_disparity, o.leftmost_valid, o.rightmost_disparity,
                 o.rightmost_valid, evidence);
  g_assert_false(o.leftmost_valid || o.rightmost_valid);
  g_assert_false(o.valid);
  g_assert_cmpfloat(evidence, ==, 0.0);
}

}  // namespace

int main(int argc, char **argv) {
  g_test_init(&argc, &argv, nullptr);
  g_test_add_func("/shape/at-disparity", test_shape_at_disparity);
  g_test_add_func("/shape/narrow-pairs-from-shape",
                  test_narrow_pairs_from_shape);
  return g_test_run();
}
