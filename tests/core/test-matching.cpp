// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Matching the two views' regions into objects, on drawn fills whose
// disparities are known: movers one camera sees alone, side by side,
// stacked, at two depths, cut by a border, and partners in doubt.

#include <glib.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "filled-frames.hpp"
#include "objects.hpp"
#include "reldisp-core.h"
#include "synthetic-stereo.hpp"

namespace {

using filled::analyse_fills;
using filled::analyse_frames;
using filled::Fill;

// Nothing of r is valid, and the left view's first region is left
// unmatched.
void assert_left_unpaired(const ReldispResult &r) {
  for (uint32_t k = 0; k < r.n_objects; k++) g_assert_false(r.objects[k].valid);
  g_assert_cmpint(r.regions[RELDISP_CAMERA_LEFT][0].object, ==, -1);
}

// One fill in each view, alone, is one valid object at disparity.
void assert_paired(const Fill &left, const Fill &right, double disparity) {
  const ReldispResult r = analyse_fills({left}, {right});
  g_assert_cmpuint(r.n_objects, ==, 1);
  g_assert_true(r.objects[0].valid);
  g_assert_cmpfloat_with_epsilon(r.objects[0].raw_disparity, disparity, 0.5);
}

// A region seen by one camera only (the other view has nothing there) is
// reported unmatched, not paired with something else.
void test_unmatched_region() {
  // A at disparity 10; B in the left view only.
  const ReldispResult r =
      analyse_fills({{60, 100, 40, 160, 200}, {220, 260, 60, 120, 30}},
                    {{50, 90, 40, 160, 200}});
  g_assert_cmpuint(r.n_regions[RELDISP_CAMERA_LEFT], ==, 2);
  g_assert_cmpuint(r.n_regions[RELDISP_CAMERA_RIGHT], ==, 1);
  g_assert_cmpuint(r.n_objects, ==, 1);
  g_assert_true(r.objects[0].valid);
  g_assert_cmpfloat_with_epsilon(r.objects[0].disparity, 10.0, 0.3);
  g_assert_cmpint(r.regions[RELDISP_CAMERA_LEFT][0].object, ==, 0);
  g_assert_cmpint(r.regions[RELDISP_CAMERA_LEFT][1].object, ==, -1);
  g_assert_cmpint(r.regions[RELDISP_CAMERA_RIGHT][0].object, ==, 0);
}

// Two movers that share columns but lie apart up and down the picture (a
// walker further back, seen above a nearer one's legs) are two objects,
// each at its own disparity.
void test_stacked_movers_apart() {
  const ReldispResult r =
      analyse_fills({{60, 140, 20, 80, 200}, {100, 200, 130, 190, 30}},
                    {{50, 130, 20, 80, 200}, {80, 180, 130, 190, 30}});
  g_assert_cmpuint(r.n_regions[RELDISP_CAMERA_LEFT], ==, 2);
  g_assert_cmpuint(r.n_regions[RELDISP_CAMERA_RIGHT], ==, 2);
  g_assert_cmpuint(r.n_objects, ==, 2);
  // Nearest first.
  const double expected[2] = {20.0, 10.0};
  for (uint32_t k = 0; k < 2; k++) {
    g_assert_true(r.objects[k].valid);
    g_assert_true(r.objects[k].leftmost_valid && r.objects[k].rightmost_valid);
    g_assert_cmpfloat_with_epsilon(r.objects[k].raw_disparity, expected[k],
                                   0.5);
  }
}

// A bar the other camera shows twice, as two bars alike at different
// disparities, is not paired with either: which one is its partner is not
// known, and a guess is wrong half the time.
void test_ambiguous_partner_refused() {
  const ReldispResult r =
      analyse_fills({{150, 158, 40, 160, 200}},
                    {{140, 148, 40, 160, 200}, {100, 108, 40, 160, 200}});
  g_assert_cmpuint(r.n_regions[RELDISP_CAMERA_LEFT], ==, 1);
  g_assert_cmpuint(r.n_regions[RELDISP_CAMERA_RIGHT], ==, 2);
  assert_left_unpaired(r);
  // Shown once, the same bar is paired.
  assert_paired({150, 158, 40, 160, 200}, {140, 148, 40, 160, 200}, 10.0);
}

// Each view made one region of its fills.
void assert_one_region_per_view(const ReldispResult &r) {
  g_assert_cmpuint(r.n_regions[RELDISP_CAMERA_LEFT], ==, 1);
  g_assert_cmpuint(r.n_regions[RELDISP_CAMERA_RIGHT], ==, 1);
}

// Every object of r, with its box and pairs, in the test's log.
void log_objects(const ReldispResult &r) {
  for (uint32_t k = 0; k < r.n_objects; k++) {
    const ReldispObject &o = r.objects[k];
    g_test_message("object [%.1f, %.1f) pairs %.2f (%d) %.2f (%d)", o.left.x0,
                   o.left.x1, o.leftmost_disparity, o.leftmost_valid,
                   o.rightmost_disparity, o.rightmost_valid);
  }
}

// The valid objects of r, in its order (nearest first).
std::vector<const ReldispObject *> valid_objects(const ReldispResult &r) {
  std::vector<const ReldispObject *> found;
  for (uint32_t k = 0; k < r.n_objects; k++)
    if (r.objects[k].valid) found.push_back(&r.objects[k]);
  return found;
}

// Two textured movers, B over left-view columns [b0, b1) at disparity
// b_disparity on rows 40-160 and A over [a0, a1) at a_disparity on rows
// [a_y0, 160), analysed.
ReldispResult analyse_side_by_side(int b0, int b1, int b_disparity, int a0,
                                   int a1, int a_disparity, int a_y0 = 40) {
  const Fill b_left{b0, b1, 40, 160, 120, 1}, a_left{a0, a1, a_y0, 160, 150, 2};
  const Fill b_right{b0 - b_disparity, b1 - b_disparity, 40, 160, 120, 1},
      a_right{a0 - a_disparity, a1 - a_disparity, a_y0, 160, 150, 2};
  return analyse_fills({b_left, a_left}, {b_right, a_right});
}

// Two movers side by side in one region per view, the farther (less
// disparity) on the left, reported as two valid objects: each at its own
// disparity, its left-view box from its own outer edge (outer[0] and
// outer[1]) to within slack px of its inner one (inner[0], inner[1]), its
// one pair that outer edge.
void assert_cut_in_two(const ReldispResult &r, const double (&disparity)[2],
                       const double (&outer)[2], const double (&inner)[2],
                       double slack) {
  assert_one_region_per_view(r);
  log_objects(r);
  std::vector<const ReldispObject *> found = valid_objects(r);
  g_assert_cmpuint(found.size(), ==, 2);
  std::sort(found.begin(), found.end(),
            [](const ReldispObject *x, const ReldispObject *y) {
              return x->raw_disparity < y->raw_disparity;
            });
  for (int k = 0; k < 2; k++) {
    const ReldispObject &o = *found[k];
    g_assert_cmpfloat_with_epsilon(o.raw_disparity, disparity[k], 0.5);
    g_assert_cmpfloat_with_epsilon(k == 0 ? o.left.x1 : o.left.x0, inner[k],
                                   slack);
    g_assert_cmpfloat_with_epsilon(k == 0 ? o.left.x0 : o.left.x1, outer[k],
                                   1.0);
    g_assert_true(k == 0 ? o.leftmost_valid && !o.rightmost_valid
                         : o.rightmost_valid && !o.leftmost_valid);
  }
}

// Two textured movers side by side at other depths, touching in both
// views, are one region each; the left-most pair is the one's, the
// right-most the other's.  Their mean is a depth where nothing is: two
// objects are reported, each at its own disparity from its own pair.
void test_side_by_side_divided() {
  // B at disparity 10 on the left, A at 15 in front of it on the right.
  // Each one's box is its own mover's side of the region (B [80, 170),
  // A [170, 200) in the left view), cut within a strip (8 px).
  assert_cut_in_two(analyse_side_by_side(80, 170, 10, 170, 200, 15),
                    {10.0, 15.0}, {80.0, 200.0}, {170.0, 170.0}, 8.0);
}

// Two textured movers side by side 10 px apart, nearer together than
// growing the moving blocks joins (one region each view), at depths 2 px
// apart: their pairs part, but the strips, matched at half the width,
// cannot tell 3 and 4 reduced px apart.  The columns without motion
// between them divide them: each is an object at its own disparity, its
// box up to its side of the gap.  Without it the region was one object at
// the nearer one's pair, its box over both.  A is 0.4 of B's height, so
// the motion is not divided before (two movers alike in height are, and a
// mover half another's height beside it: core/division/).
void test_side_by_side_across_a_gap() {
  // B at disparity 6 on the left, A at 8 on the right; each box ends at
  // its side of the gap [150, 160) in the left view, give or take a
  // reduced column.
  assert_cut_in_two(analyse_side_by_side(80, 150, 6, 160, 220, 8, 112),
                    {6.0, 8.0}, {80.0, 220.0}, {150.0, 160.0}, 2.0);
}

// Two movers at one depth (6 px) 30 px apart, further than growing the
// moving blocks joins: two regions each view.  Within the wider one's
// width of each other they were joined as the pieces of one mover (two
// arms beside a still torso); together 150 px wide, 25 times their
// disparity (2 m for cameras 8 cm apart), they are two movers, two objects.
void test_side_by_side_at_one_depth_apart() {
  const ReldispResult r = analyse_side_by_side(80, 140, 6, 170, 230, 6);
  log_objects(r);
  g_assert_cmpuint(r.n_regions[RELDISP_CAMERA_LEFT], ==, 2);
  g_assert_cmpuint(r.n_regions[RELDISP_CAMERA_RIGHT], ==, 2);
  const std::vector<const ReldispObject *> found = valid_objects(r);
  g_assert_cmpuint(found.size(), ==, 2);
  for (const ReldispObject *o : found) {
    g_assert_cmpfloat_with_epsilon(o->raw_disparity, 6.0, 0.5);
    g_assert_cmpfloat(o->left.x1 - o->left.x0, <=, 60.0 + 2.0);
  }
}

// Two movers at one depth (12 px) 30 px apart, each 60 px wide and of one
// height: together 150 px, 12.5 times their disparity, as wide as one
// mover with its arms out may be.  The gap between them is narrower than
// either, which the still torso between two swinging arms is not: two
// objects (before, one, and on the plaza footage two people walking side
// by side were one object in 217 frames of 794 at 16 px).  Two arms 20 px
// wide and 50 px apart at that depth stay one mover's pieces.
void test_side_by_side_at_one_depth_near() {
  const ReldispResult people = analyse_side_by_side(80, 140, 12, 170, 230, 12);
  log_objects(people);
  g_assert_cmpuint(people.n_regions[RELDISP_CAMERA_LEFT], ==, 2);
  const std::vector<const ReldispObject *> two = valid_objects(people);
  g_assert_cmpuint(two.size(), ==, 2);
  for (const ReldispObject *o : two) {
    g_assert_cmpfloat_with_epsilon(o->raw_disparity, 12.0, 0.5);
    g_assert_cmpfloat(o->left.x1 - o->left.x0, <=, 60.0 + 2.0);
  }

  const ReldispResult arms = analyse_side_by_side(80, 100, 12, 150, 170, 12);
  log_objects(arms);
  g_assert_cmpuint(arms.n_regions[RELDISP_CAMERA_LEFT], ==, 2);
  const std::vector<const ReldispObject *> one = valid_objects(arms);
  g_assert_cmpuint(one.size(), ==, 1);
  g_assert_cmpfloat(one[0]->left.x0, <=, 81.0);
  g_assert_cmpfloat(one[0]->left.x1, >=, 169.0);
}

// Side by side again, the near one far nearer (30 px against 10): it
// hides 20 px more of the far one in the right view, so the region is
// 20 px narrower there than in the left view, more than one mover's depth
// explains.  The pictures at both extremities show each edge at its own
// pair, so the regions are one another's partners, cut into two objects.
// Where the right view shows another thing in B's place (another
// texture), its left edge is not B's seen twice: B is not measured, and A
// is, on its right edge alone.
void test_side_by_side_at_two_depths() {
  auto analyse = [](uint32_t b_right_texture) {
    const Fill b_left{80, 170, 40, 160, 120, 1},
        a_left{170, 230, 40, 160, 170, 2};
    const Fill b_right{70, 160, 40, 160, 120, b_right_texture},
        a_right{140, 200, 40, 160, 170, 2};
    return analyse_fills({b_left, a_left}, {b_right, a_right});
  };
  const ReldispResult r = analyse(1);
  assert_one_region_per_view(r);
  log_objects(r);
  const std::vector<const ReldispObject *> found = valid_objects(r);
  g_assert_cmpuint(found.size(), ==, 2);
  // Nearest first.
  const double disparity[2] = {30.0, 10.0};
  for (int k = 0; k < 2; k++) {
    const ReldispObject &o = *found[k];
    g_assert_cmpfloat_with_epsilon(o.raw_disparity, disparity[k], 0.5);
    // Cut where B stops showing in both views (left column 150: A hides
    // the rest of it from the right camera) or up to a strip (8 px) past
    // where A begins in the left view.
    const double cut = k == 0 ? o.left.x0 : o.left.x1;
    g_assert_cmpfloat(cut, >=, 150.0 - 1.0);
    g_assert_cmpfloat(cut, <=, 170.0 + 8.0);
    g_assert_cmpfloat_with_epsilon(k == 0 ? o.left.x1 : o.left.x0,
                                   k == 0 ? 230.0 : 80.0, 1.0);
  }
  const ReldispResult other = analyse(3);
  const std::vector<const ReldispObject *> near_only = valid_objects(other);
  g_assert_cmpuint(near_only.size(), ==, 1);
  g_assert_true(near_only[0]->rightmost_valid && !near_only[0]->leftmost_valid);
  g_assert_cmpfloat_with_epsilon(near_only[0]->raw_disparity, 30.0, 0.5);
}

// The side-by-side movers again, the near one running out of the left
// view at its right border: its right-most pair cannot be used, and the
// region's one pair is the far mover's left-most.  The object is trimmed
// to the columns the strips show at that pair's depth, its box the far
// mover's [80, 170) and not the region's [80, 320).
void test_one_pair_trimmed_to_its_depth() {
  const Fill b_left{80, 170, 40, 160, 120, 1},
      a_left{170, 320, 40, 160, 150, 2};
  const Fill b_right{70, 160, 40, 160, 120, 1},
      a_right{155, 305, 40, 160, 150, 2};
  const ReldispResult r = analyse_fills({b_left, a_left}, {b_right, a_right});
  assert_one_region_per_view(r);
  g_assert_true(r.regions[RELDISP_CAMERA_LEFT][0].right_at_border);
  g_assert_cmpuint(r.n_objects, ==, 1);
  const ReldispObject &o = r.objects[0];
  g_test_message("object [%.1f, %.1f) at %.2f px", o.left.x0, o.left.x1,
                 o.raw_disparity);
  g_assert_true(o.valid);
  g_assert_true(o.leftmost_valid && !o.rightmost_valid);
  g_assert_cmpfloat_with_epsilon(o.raw_disparity, 10.0, 0.5);
  g_assert_cmpfloat_with_epsilon(o.left.x0, 80.0, 1.0);
  // Within two strips (16 px) of the edge, never past it into the other.
  g_assert_cmpfloat(o.left.x1, <=, 170.0);
  g_assert_cmpfloat(o.left.x1, >=, 154.0);
  g_assert_cmpfloat_with_epsilon(o.right.x1, o.left.x1 - 10.0, 0.5);
  g_assert_false(o.left.right_at_border);
}

// A near mover A (disparity 30) in front of a far one B (10) that shows
// left of it in the left view only: the right camera, 8 cm further right,
// sees A hide all of B.  The left view's region is 12 px wider than the
// right view's, more than one mover's depth explains, and its left-most
// pair (B's edge in the left view, A's in the right one: 18 px) is
// neither mover's.  The pictures bear out the right-most pair alone: the
// regions are one another's partners on that side, the object is A at 30
// with that one pair, its box trimmed to A's columns.  Where the right
// view shows another thing in A's place (another texture), nothing bears
// the match out and nothing is paired.
void test_near_edge_alone_paired() {
  auto analyse = [](uint32_t a_right_texture) {
    const Fill b_left{118, 160, 40, 160, 120, 1},
        a_left{130, 220, 40, 160, 170, 2};
    const Fill b_right{108, 150, 40, 160, 120, 1},
        a_right{100, 190, 40, 160, 170, a_right_texture};
    return analyse_fills({b_left, a_left}, {b_right, a_right});
  };
  const ReldispResult r = analyse(2);
  assert_one_region_per_view(r);
  log_objects(r);
  const std::vector<const ReldispObject *> found = valid_objects(r);
  g_assert_cmpuint(found.size(), ==, 1);
  const ReldispObject &o = *found[0];
  g_assert_true(o.rightmost_valid && !o.leftmost_valid);
  g_assert_cmpfloat_with_epsilon(o.raw_disparity, 30.0, 0.5);
  g_assert_cmpfloat_with_epsilon(o.left.x1, 220.0, 1.0);
  g_assert_cmpfloat(o.left.x0, >=, 130.0 - 8.0);
  g_assert_cmpuint(valid_objects(analyse(3)).size(), ==, 0);
}

// A textured bar at disparity 10 brightens over its middle in the next
// frame; the right view's brightened part starts and ends 3 px further
// right than the left view's, as the threshold can place both ends of a
// thin stripe's motion apart from the pictures (the crowd's tape).  Both
// pairs read 7 and agree, yet the pictures at both extremities fit 3 px
// away, at 10: neither stands.  The bar may still be measured by its
// depth (its strips and the pictures at its edges, as a nearer mover
// inside a region is), at 10, never at 7.  Brightened where the left
// view's part is, the same bar is measured at 10.
void test_misplaced_together_refused() {
  const Fill bar_left{100, 200, 40, 160, 120, 1},
      bar_right{90, 190, 40, 160, 120, 1};
  auto brightened = [&](int right_shift) {
    const Fill part_left{120, 180, 40, 160, 150, 1, 100};
    const Fill part_right{
        110 + right_shift, 170 + right_shift, 40, 160, 150, 1, 90};
    return analyse_frames({{{bar_left}, {bar_right}},
                           {{bar_left}, {bar_right}},
                           {{bar_left, part_left}, {bar_right, part_right}}})
        .back();
  };
  const ReldispResult misplaced = brightened(3);
  assert_one_region_per_view(misplaced);
  for (uint32_t k = 0; k < misplaced.n_objects; k++) {
    const ReldispObject &o = misplaced.objects[k];
    g_test_message("misplaced: pairs %.2f (valid %d) and %.2f (valid %d)",
                   o.leftmost_disparity, o.leftmost_valid,
                   o.rightmost_disparity, o.rightmost_valid);
    if (o.leftmost_valid)
      g_assert_cmpfloat_with_epsilon(o.leftmost_disparity, 10.0, 0.5);
    if (o.rightmost_valid)
      g_assert_cmpfloat_with_epsilon(o.rightmost_disparity, 10.0, 0.5);
  }
  const ReldispResult placed = brightened(0);
  g_assert_cmpuint(placed.n_objects, ==, 1);
  g_assert_true(placed.objects[0].valid);
  g_assert_cmpfloat_with_epsilon(placed.objects[0].raw_disparity, 10.0, 0.5);
}

// Two textured bars side by side, A at disparity 10 and B beyond it at 6,
// brighten together in the next frame; the right view's brightened part
// of A starts 4 px later than it should, as the threshold can place a
// faint edge of motion (the crowd at noise 2, frame 461: a figure's edge
// at 12.1 px read 9.1).  Both pairs then read 6 and agree, yet the
// pictures at the left extremity fit 4 px nearer, at A's 10, beyond the
// 3 px first searched: that pair does not stand, and the object reads B's
// 6 from its right-most pair alone.  A may be measured by its depth
// instead (its strips and the pictures at its edges), at 10 over its own
// columns.  Brightened where the left view's part is, A's left edge reads
// 10 and B's right edge 6.
void test_agreeing_pair_placed_further_dropped() {
  const synthetic::Texture a_waves(31, 120, 60, 8), a_bright(31, 150, 60, 8);
  const synthetic::Texture b_waves(32, 120, 60, 8), b_bright(32, 150, 60, 8);
  auto bar = [](int x0, int x1, int origin, const synthetic::Texture &waves) {
    return Fill{x0, x1, 40, 160, 0, 0, origin, &waves};
  };
  const Fill a_left = bar(100, 160, 100, a_waves),
             b_left = bar(160, 220, 160, b_waves);
  const Fill a_right = bar(90, 150, 90, a_waves),
             b_right = bar(154, 214, 154, b_waves);
  auto brightened = [&](int late) {
    const Fill a_part_left = bar(110, 160, 100, a_bright),
               b_part_left = bar(160, 200, 160, b_bright);
    const Fill a_part_right = bar(100 + late, 150, 90, a_bright),
               b_part_right = bar(154, 194, 154, b_bright);
    return analyse_frames({{{a_left, b_left}, {a_right, b_right}},
                           {{a_left, b_left}, {a_right, b_right}},
                           {{a_left, b_left, a_part_left, b_part_left},
                            {a_right, b_right, a_part_right, b_part_right}}})
        .back();
  };
  auto print = [](const ReldispResult &r) {
    for (uint32_t k = 0; k < r.n_objects; k++) {
      const ReldispObject &o = r.objects[k];
      g_test_message("[%.1f, %.1f) pairs %.2f (valid %d) and %.2f (valid %d)",
                     o.left.x0, o.left.x1, o.leftmost_disparity,
                     o.leftmost_valid, o.rightmost_disparity,
                     o.rightmost_valid);
    }
  };
  const ReldispResult late = brightened(4);
  print(late);
  int b_found = 0;
  for (const ReldispObject *o : valid_objects(late)) {
    if (std::fabs(o->raw_disparity - 10.0) <= 0.5) {
      // A by its depth, over A's columns.
      g_assert_true(o->leftmost_valid && o->rightmost_valid);
      g_assert_cmpfloat(o->left.x0, >=, 100.0 - 8.0);
      g_assert_cmpfloat(o->left.x1, <=, 160.0 + 8.0);
      continue;
    }
    b_found++;
    g_assert_false(o->leftmost_valid);
    g_assert_true(o->rightmost_valid);
    g_assert_cmpfloat_with_epsilon(o->raw_disparity, 6.0, 0.5);
    // Its box reaches no further than the columns at its depth: B's.
    g_assert_cmpfloat(o->left.x0, >=, 160.0 - 8.0);
  }
  g_assert_cmpint(b_found, ==, 1);
  const ReldispResult on_time = brightened(0);
  print(on_time);
  bool seen[2] = {false, false};
  for (const ReldispObject *o : valid_objects(on_time)) {
    if (std::fabs(o->raw_disparity - 10.0) <= 0.5) seen[0] = true;
    if (std::fabs(o->raw_disparity - 6.0) <= 0.5) seen[1] = true;
  }
  g_assert_true(seen[0] && seen[1]);
}

// An edge moving less than a pixel is a sliver of motion with no shape to
// tell its partner by: two slivers on the same rows are not paired, where
// two bars as far apart are.
void test_sliver_not_paired() {
  const ReldispResult slivers =
      analyse_fills({{150, 152, 40, 160, 200}}, {{120, 122, 40, 160, 200}});
  assert_one_region_per_view(slivers);
  assert_left_unpaired(slivers);
  assert_paired({150, 158, 40, 160, 200}, {120, 128, 40, 160, 200}, 30.0);
}

// One mover's two extremity pairs agree within 1 px, or within 8 % of the
// larger where that is more (a near walker's hands and shoulders).  With
// a floor of 2 px, two figures at close depths (7-9 px) in one region
// agreed, and the region read their mean, a depth where neither is.
void test_pairs_agree_within_a_pixel() {
  g_assert_false(reldisp::too_far_apart(8.9, 8.0));
  g_assert_true(reldisp::too_far_apart(8.9, 7.4));
  g_assert_true(reldisp::too_far_apart(-4.0, -2.5));
  g_assert_false(reldisp::too_far_apart(30.0, 28.0));
  g_assert_true(reldisp::too_far_apart(30.0, 27.5));
}

// The rows offset of one mover's two boxes: the mean of its tops' and
// bottoms' offsets where they agree within the thresholding's pixel or
// two, else the one nearer the cameras' offset (a top found a block lower
// in one view made the far figure's arm 3.5 rows off), and where a border
// cuts one, the other.
void test_rows_offset_of_boxes() {
  g_assert_cmpfloat(reldisp::boxes_vertical_offset(1.0, true, 0.0, true, 0.0),
                    ==, 0.5);
  g_assert_cmpfloat(reldisp::boxes_vertical_offset(7.0, true, 0.0, true, 0.0),
                    ==, 0.0);
  g_assert_cmpfloat(reldisp::boxes_vertical_offset(7.0, true, 0.0, true, 6.0),
                    ==, 7.0);
  g_assert_cmpfloat(reldisp::boxes_vertical_offset(7.0, false, 0.0, true, 6.0),
                    ==, 0.0);
  g_assert_cmpfloat(reldisp::boxes_vertical_offset(7.0, true, 0.0, false, 0.0),
                    ==, 7.0);
  g_assert_cmpfloat(reldisp::boxes_vertical_offset(7.0, false, 0.0, false, 3.0),
                    ==, 3.0);
}

// A small mover beside a wide one that the right border cuts off, at the
// same depth (7 px) and on shared rows, 40 px apart: the cut region's width
// is no mover's size, so the small one is not taken for a piece of it (the
// far waving figure's arm beside two walkers leaving the crowd's view) and
// is measured on its own.  Whole, as wide, the same two are one mover's
// pieces (an arm swung out beside a torso), 100 px together, within 16
// times their disparity.  At 5 px, where this was first drawn, they are
// too wide together for one mover.
void test_cut_region_not_a_size() {
  auto analyse = [](int wide_x1) {
    const Fill small_left{210, 220, 80, 100, 90, 4},
        wide_left{260, wide_x1, 40, 190, 170, 5};
    const Fill small_right{203, 213, 80, 100, 90, 4},
        wide_right{253, wide_x1 - 7, 40, 190, 170, 5};
    return analyse_fills({small_left, wide_left}, {small_right, wide_right});
  };
  const ReldispResult cut = analyse(320);
  log_objects(cut);
  const ReldispObject *small = nullptr;
  for (uint32_t k = 0; k < cut.n_objects; k++)
    if (cut.objects[k].left.x1 <= 225.0) small = &cut.objects[k];
  g_assert_nonnull(small);
  g_assert_true(small->valid);
  g_assert_cmpfloat_with_epsilon(small->raw_disparity, 7.0, 0.5);

  const ReldispResult whole = analyse(310);
  log_objects(whole);
  g_assert_cmpuint(whole.n_objects, ==, 1);
  g_assert_cmpfloat(whole.objects[0].left.x0, <=, 211.0);
  g_assert_cmpfloat(whole.objects[0].left.x1, >=, 309.0);
}

}  // namespace

int main(int argc, char **argv) {
  g_test_init(&argc, &argv, nullptr);
  g_test_add_func("/matching/unmatched-region", test_unmatched_region);
  g_test_add_func("/matching/stacked-movers-apart", test_stacked_movers_apart);
  g_test_add_func("/matching/side-by-side-divided", test_side_by_side_divided);
  g_test_add_func("/matching/side-by-side-across-a-gap",
                  test_side_by_side_across_a_gap);
  g_test_add_func("/matching/side-by-side-at-one-depth-apart",
                  test_side_by_side_at_one_depth_apart);
  g_test_add_func("/matching/side-by-side-at-one-depth-near",
                  test_side_by_side_at_one_depth_near);
  g_test_add_func("/matching/side-by-side-at-two-depths",
                  test_side_by_side_at_two_depths);
  g_test_add_func("/matching/near-edge-alone-paired",
                  test_near_edge_alone_paired);
  g_test_add_func("/matching/one-pair-trimmed-to-its-depth",
                  test_one_pair_trimmed_to_its_depth);
  g_test_add_func("/matching/misplaced-together-refused",
                  test_misplaced_together_refused);
  g_test_add_func("/matching/agreeing-pair-placed-further-dropped",
                  test_agreeing_pair_placed_further_dropped);
  g_test_add_func("/matching/sliver-not-paired", test_sliver_not_paired);
  g_test_add_func("/matching/cut-region-not-a-size",
                  test_cut_region_not_a_size);
  g_test_add_func("/matching/rows-offset-of-boxes", test_rows_offset_of_boxes);
  g_test_add_func("/matching/pairs-agree-within-a-pixel",
                  test_pairs_agree_within_a_pixel);
  g_test_add_func("/matching/ambiguous-partner-refused",
                  test_ambiguous_partner_refused);
  return g_test_run();
}
