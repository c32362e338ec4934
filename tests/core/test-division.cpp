// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Motion divided along its columns where it holds more than one mover:
// two people side by side whose grown blocks touch, a tape running from a
// mover further than any limb reaches; and kept whole where it is one
// mover's (an arm held out, a hand beside a body).

#include <glib.h>

#include <cmath>
#include <vector>

#include "filled-frames.hpp"
#include "reldisp-core.h"

namespace {

using filled::Fill;

// Movers drawn at one disparity in both views: each fill of the left view
// is shifted by disparity in the right view.
ReldispResult analyse_at(const std::vector<Fill> &left, int disparity) {
  std::vector<Fill> right = left;
  for (Fill &f : right) {
    f.x0 -= disparity;
    f.x1 -= disparity;
  }
  return filled::analyse_fills(left, right);
}

void log_result(const ReldispResult &r) {
  for (int c = 0; c < 2; c++)
    for (uint32_t k = 0; k < r.n_regions[c]; k++) {
      const ReldispRegion &g = r.regions[c][k];
      g_test_message(
          "camera %d region [%.1f, %.1f) rows [%.0f, %.0f) "
          "divided %d %d",
          c, g.x0, g.x1, g.y0, g.y1, g.left_divided, g.right_divided);
    }
  for (uint32_t k = 0; k < r.n_objects; k++) {
    const ReldispObject &o = r.objects[k];
    g_test_message("object [%.1f, %.1f) valid %d pairs %.2f (%d) %.2f (%d)",
                   o.left.x0, o.left.x1, o.valid, o.leftmost_disparity,
                   o.leftmost_valid, o.rightmost_disparity, o.rightmost_valid);
  }
}

// One region in each view, divided nowhere, and one object.
void assert_one_undivided_object(const ReldispResult &r) {
  log_result(r);
  for (int c = 0; c < 2; c++) {
    g_assert_cmpuint(r.n_regions[c], ==, 1);
    g_assert_false(r.regions[c][0].left_divided);
    g_assert_false(r.regions[c][0].right_divided);
  }
  g_assert_cmpuint(r.n_objects, ==, 1);
}

// Two regions in each view, divided from each other, and two valid
// objects at 6 px, each measured on its outer side and at most width px
// wide (give or take a block); the inner sides end at the division, not
// at a mover.  The left mover starts left of x = 80.
void assert_divided_in_two(const ReldispResult &r, double width) {
  log_result(r);
  for (int c = 0; c < 2; c++) {
    g_assert_cmpuint(r.n_regions[c], ==, 2);
    g_assert_true(r.regions[c][0].right_divided);
    g_assert_false(r.regions[c][0].left_divided);
    g_assert_true(r.regions[c][1].left_divided);
    g_assert_false(r.regions[c][1].right_divided);
  }
  int valid = 0;
  for (uint32_t k = 0; k < r.n_objects; k++) {
    const ReldispObject &o = r.objects[k];
    if (!o.valid) continue;
    valid++;
    g_assert_cmpfloat_with_epsilon(o.raw_disparity, 6.0, 0.5);
    const bool left_one = o.left.x0 < 80.0;
    g_assert_true(left_one ? o.leftmost_valid && !o.rightmost_valid
                           : o.rightmost_valid && !o.leftmost_valid);
    g_assert_cmpfloat(o.left.x1 - o.left.x0, <=, width + 8.0);
  }
  g_assert_cmpint(valid, ==, 2);
}

// Two textured movers of one height at one depth (6 px), 10 px apart:
// growing the moving blocks joins them (one region each view before).
// Alike, with no motion between them, they are two movers.
void test_side_by_side_divided() {
  const Fill b{60, 100, 40, 160, 120, 1}, a{110, 150, 40, 160, 150, 2};
  assert_divided_in_two(analyse_at({b, a}, 6), 40.0);
}

// A mover 80 px tall and 40 px wide 10 px beside one 160 px tall, nothing
// moving between them (on the plaza footage, a walker beside two walking
// one behind the other, whose outlines make one): half the taller's
// height, and half as wide as it is high, it is a body of its own, and
// they are two.  Before, with three fifths of the height asked, one
// region and one object over both.
void test_beside_a_taller_one_divided() {
  const Fill b{60, 100, 80, 160, 120, 1}, a{110, 150, 40, 200, 150, 2};
  assert_divided_in_two(analyse_at({b, a}, 6), 40.0);
}

// A thin tape (8 px high) running 140 px from a mover 120 px tall, further
// than a limb of it could: not the mover's.  The mover is one region whose
// left side is divided from the tape; the tape is no region (as a band
// crossing the picture is none), so no pair is read at its end.  Before,
// the region ran to the tape's end, and its left-most pair was the tape's.
void test_tape_passing_a_mover() {
  const Fill tape{40, 180, 96, 104, 150, 3}, mover{180, 230, 40, 160, 120, 4};
  const ReldispResult r = analyse_at({tape, mover}, 6);
  log_result(r);
  for (int c = 0; c < 2; c++) {
    g_assert_cmpuint(r.n_regions[c], ==, 1);
    const ReldispRegion &g = r.regions[c][0];
    const double shift = c == RELDISP_CAMERA_RIGHT ? 6.0 : 0.0;
    g_assert_cmpfloat(g.x0, >=, 180.0 - shift - 8.0);
    g_assert_cmpfloat_with_epsilon(g.x1, 230.0 - shift, 1.0);
    g_assert_true(g.left_divided);
    g_assert_true(g.left_at_border);
  }
  g_assert_cmpuint(r.n_objects, ==, 1);
  const ReldispObject &o = r.objects[0];
  g_assert_true(o.valid);
  g_assert_false(o.leftmost_valid);
  g_assert_true(o.rightmost_valid);
  g_assert_cmpfloat_with_epsilon(o.rightmost_disparity, 6.0, 0.5);
}

// An arm held out 30 px from a body 120 px tall is within a limb's reach:
// one region, undivided, its left-most pair the arm's tip.
void test_arm_stays_with_its_body() {
  const Fill arm{120, 150, 80, 88, 150, 5}, body{150, 190, 40, 160, 120, 6};
  const ReldispResult r = analyse_at({arm, body}, 6);
  assert_one_undivided_object(r);
  const ReldispObject &o = r.objects[0];
  g_assert_true(o.valid && o.leftmost_valid && o.rightmost_valid);
  g_assert_cmpfloat_with_epsilon(o.left.x0, 120.0, 1.0);
  g_assert_cmpfloat_with_epsilon(o.leftmost_disparity, 6.0, 0.5);
}

// A hand (40 px high) 8 px beside a body 120 px tall: far shorter than it,
// not a mover alike: one region with it, undivided.
void test_hand_beside_a_body_stays() {
  const Fill hand{130, 142, 90, 130, 150, 7}, body{150, 190, 40, 160, 120, 8};
  const ReldispResult r = analyse_at({hand, body}, 6);
  assert_one_undivided_object(r);
  g_assert_cmpfloat_with_epsilon(r.objects[0].left.x0, 130.0, 1.0);
}

// An arm hanging 8 px beside a body, half its height but 12 px wide: as
// tall as a body beside a taller one, but far narrower than it is long,
// a limb: one region with the body, undivided.
void test_limb_beside_a_body_stays() {
  const Fill arm{130, 142, 40, 100, 150, 7}, body{150, 190, 40, 160, 120, 8};
  const ReldispResult r = analyse_at({arm, body}, 6);
  assert_one_undivided_object(r);
  g_assert_cmpfloat_with_epsilon(r.objects[0].left.x0, 130.0, 1.0);
}

}  // namespace

int main(int argc, char **argv) {
  g_test_init(&argc, &argv, nullptr);
  g_test_add_func("/division/side-by-side-divided", test_side_by_side_divided);
  g_test_add_func("/division/beside-a-taller-one-divided",
                  test_beside_a_taller_one_divided);
  g_test_add_func("/division/limb-beside-a-body-stays",
                  test_limb_beside_a_body_stays);
  g_test_add_func("/division/tape-passing-a-mover", test_tape_passing_a_mover);
  g_test_add_func("/division/arm-stays-with-its-body",
                  test_arm_stays_with_its_body);
  g_test_add_func("/division/hand-beside-a-body-stays",
                  test_hand_beside_a_body_stays);
  return g_test_run();
}
