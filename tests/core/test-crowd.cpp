// SPDX-License-Identifier: LGPL-2.1-or-later
//
// No gross errors: every extremity pair of the synthetic scenarios checked
// against what the scene shows at its column; and the crowd scenario's
// truth (ids, which figures are in view and unoccluded, the tape); and a
// thin band across the picture kept apart from the movers it passes.

#include <glib.h>

#include <cmath>
#include <set>
#include <vector>

#include "pair-check.hpp"
#include "reldisp-core.h"
#include "reldisp-scene.h"

namespace {

// How long a scenario is played, unless said.
constexpr double kPlayedSeconds = 10.0;

// Some seconds of a scenario, tallied, the tally printed.
// The crowd's figures (test_truth).
constexpr int kCrowdFigures = 7;
// The crowd's sixth figure stands far off, waving an arm; the others walk.
constexpr int kWavingFigure = 5;

pair_check::Tally play_reported(ReldispScenario s,
                                double seconds = kPlayedSeconds,
                                double noise = pair_check::kPlayedNoise,
                                const ReldispParams *params = nullptr,
                                double vertical_shift = 0.0) {
  g_test_message("scenario %d, %.0f s, noise %.1f, right view %.1f px lower:",
                 static_cast<int>(s), seconds, noise, vertical_shift);
  const pair_check::Tally tally =
      pair_check::play(s, seconds, noise, params, vertical_shift);
  g_test_message(
      "%d frames, %.2f valid objects a frame, %d pairs: %d off > 1 px, "
      "%d off > 5 px; objects: %d off > 1 px, %d off > 5 px",
      tally.frames, tally.objects_per_frame(), tally.pairs, tally.off_1px,
      tally.off_5px, tally.objects_off_1px, tally.objects_off_5px);
  return tally;
}

void test_no_gross_errors() {
  for (ReldispScenario s : {RELDISP_SCENARIO_WALK, RELDISP_SCENARIO_STAND,
                            RELDISP_SCENARIO_TWO, RELDISP_SCENARIO_CROSS}) {
    // The walk for 20 s: its arms reach the ends of their swings where
    // one view sees them move and the other does not (12.2 s, 17.9 s).
    const pair_check::Tally tally =
        play_reported(s, s == RELDISP_SCENARIO_WALK ? 20.0 : kPlayedSeconds);
    g_assert_cmpint(tally.pairs, >, 200);
    // A pair off by more than 5 px from everything at its column.
    g_assert_cmpint(tally.off_5px, ==, 0);
  }
}

// Two walkers crossing, the near one passing in front of the far one:
// while they meet, one region holds the near walker and the part of the
// far one it does not hide, narrower in the right view by their depths'
// difference.  Each figure in view and unoccluded is measured at its own
// depth in 90 % of its frames (the target for the crowd is 80 %;
// the walkers are measured in 98.5 % and 97 %).
void test_cross_both_measured() {
  const pair_check::Tally tally =
      play_reported(RELDISP_SCENARIO_CROSS, 2 * kPlayedSeconds);
  for (int k = 0; k < 2; k++) {
    g_test_message("figure %d: measured in %d of %d frames", k + 1,
                   tally.measured[k], tally.visible[k]);
    g_assert_cmpint(tally.visible[k], >, 300);
    g_assert_cmpint(100 * tally.measured[k], >=, 90 * tally.visible[k]);
  }
}

// The crowd's other targets are not met yet (docs/limitations.md), but no
// pair it reports may be a wrong partner: a figure's edge joined to
// another's, the tape's to a figure's.
void test_crowd_no_gross_pairs() {
  const pair_check::Tally tally = play_reported(RELDISP_SCENARIO_CROWD);
  g_assert_cmpint(tally.pairs, >, 300);
  g_assert_cmpint(tally.off_5px, ==, 0);
  g_assert_cmpint(tally.objects_off_5px, ==, 0);
}

// The target: 99.5 % of the pairs within 1 px over 20 s of the
// crowd.  Where the pictures confirm a pair, it is placed between the
// pixels by them (with the pair's own disparity alone, 28 of 1,395 pairs
// were off by more than 1 px, 2.0 %), and two pairs the pictures place
// elsewhere by one shift are refused (9 of 1,435 off before, 0.63 %).
void test_crowd_pairs_within_a_pixel() {
  const pair_check::Tally tally = play_reported(RELDISP_SCENARIO_CROWD, 20.0);
  g_assert_cmpint(tally.pairs, >, 1000);
  g_assert_cmpint(1000 * tally.off_1px, <=, 5 * tally.pairs);
}

// Each figure wholly in view and unoccluded is measured in 80 % of its
// frames: the target, met by the six walkers and not by the far
// figure waving an arm 6 px thick that moves at most 2 px a frame
// (docs/limitations.md), whose floor holds what is met.  The seventh
// walker, at 7 m, added so that six figures walk, passes close beside the
// ones at 5 and 6.5 m and was one region with them in 22-34 frames each
// (the three at 77-79 %) until two movers whose pairs part were cut where
// the region shows no motion between them (81-83 %).  With six figures,
// over 20 s at noise 1: a tape at a figure's
// head that stays a band, the rows it crosses left out at an extremity, and a
// near figure in front of a far one keeping its own depth brought the
// figure-frames measured from 615 of 1,268 to 748; movers found by their
// depth inside a region to 852, with one edge the pictures bear out to
// 912, and outlines sampled over more rows where a region's strips had too
// few moving samples to 923 (the third figure, behind the tape, from 267 of
// its 349 frames to 288).  The waving figure's arm, narrower than the band
// its ends' pictures are compared in, is measured by its shape where that
// tells (70 of its 266 frames before, 78 with it); its boxes' rows offset
// taken from their tops or their bottoms alone where the two disagree (a
// top found a block lower in one view, 121), and a track whose depth is in
// doubt refusing no depth (123), and a farther mover followed before
// keeping its pair in a nearer one's region (130); all figures from 960
// of 1,268 figure-frames to 1,024.  With the seventh, 1,051 of 1,365, and
// with the cut at a gap 1,084; with regions wider together than 16 times
// their disparity not joined, 1,092.  A figure counts as measured where a
// valid object over its columns reads its depth
// (pair_check::measuring_object).
void test_crowd_figures_measured() {
  const pair_check::Tally tally = play_reported(RELDISP_SCENARIO_CROWD, 20.0);
  int measured = 0, visible = 0;
  for (int k = 0; k < kCrowdFigures; k++) {
    g_test_message("figure %d: measured in %d of %d frames", k + 1,
                   tally.measured[k], tally.visible[k]);
    g_assert_cmpint(tally.visible[k], >, 100);
    measured += tally.measured[k];
    visible += tally.visible[k];
  }
  g_assert_cmpint(100 * measured, >=, 78 * visible);
  for (int k = 0; k < kCrowdFigures; k++)
    if (k != kWavingFigure)
      g_assert_cmpint(100 * tally.measured[k], >=, 80 * tally.visible[k]);
  g_assert_cmpint(100 * tally.measured[kWavingFigure], >=,
                  40 * tally.visible[kWavingFigure]);
  // Held objects: the waving figure through the turns of its wave, where
  // the two frames differenced show its arm in one place (measured or held
  // at its depth in 186 of its 266 frames, 130 measured; with the seventh
  // walker passing in front of it, 154 of 232, 116 measured), and no held
  // object more than 5 px from every figure in its columns (a depth held
  // past its mover: before held movers had to stay in place away from the
  // sides of the picture, 74 of 1,337), nor two over one another (one arm
  // held by two tracks: 2 pairs of 181 held objects before a mover was
  // held only by the track measured last).
  g_test_message(
      "%d held objects: %d off > 1 px, %d off > 5 px; the waving "
      "figure held at its depth in %d frames",
      tally.held_objects, tally.held_off_1px, tally.held_off_5px,
      tally.held[kWavingFigure]);
  g_assert_cmpint(tally.held_objects, >, 50);
  g_assert_cmpint(tally.held_off_5px, ==, 0);
  g_assert_cmpint(tally.held_overlaps, ==, 0);
  g_assert_cmpint(100 * tally.held_off_1px, <=, tally.held_objects);
  g_assert_cmpint(
      100 * (tally.measured[kWavingFigure] + tally.held[kWavingFigure]), >=,
      60 * tally.visible[kWavingFigure]);
}

// At the test source's default noise (2): the far figure's arm tip,
// narrower than the band the pictures are compared in, is no longer paired
// where the pictures at both its ends fit nowhere (16 of 1,455 pairs were
// off by more than 1 px with it, 11 without); a pair that agrees with the
// other one is dropped where the pictures, searched further, place it
// elsewhere, and one the depth check leaves alone stands only on its
// pictures (9 of 1,449); a thin mover's pairs are placed nearer the
// pictures' edges (7 of 1,453).  With a seventh figure, a pair that the
// pictures fit nowhere near is dropped where they confirm the other one,
// though the two agree: a near arm's tip, found in one view only, read a
// farther figure's depth beside it, 5.7 px off (frame 430; 4 of 2,921
// off by more than 1 px, 6 of 2,925 and that one before).
void test_crowd_pairs_at_noise_2() {
  const pair_check::Tally tally =
      play_reported(RELDISP_SCENARIO_CROWD, 20.0, 2.0);
  g_assert_cmpint(tally.pairs, >, 1000);
  g_assert_cmpint(tally.off_5px, ==, 0);
  // 99.5 % within 1 px.
  g_assert_cmpint(1000 * tally.off_1px, <=, 5 * tally.pairs);
}

// Cameras at different heights, nothing set: the right view 6 px lower,
// within vertical-tolerance, so every region still pairs, but the pictures
// at the extremities are compared 6 rows apart.  Matched with an offset
// of 0 the crowd read 78 of 1,805 pairs off by more than 1 px and 5 by more
// than 5 px; with the offset estimated and used, 6 of 2,553 and none.  With
// a seventh figure one pair was 5.8 px off (frame 195) until a pair the
// pictures fit nowhere near no longer stood by one they confirm: 4 of
// 2,993 off by more than 1 px, none by 5.
void test_crowd_cameras_at_different_heights() {
  const pair_check::Tally tally = play_reported(
      RELDISP_SCENARIO_CROWD, 20.0, pair_check::kPlayedNoise, nullptr, 6.0);
  g_assert_cmpint(tally.pairs, >, 2000);
  g_assert_cmpint(tally.off_5px, ==, 0);
  g_assert_cmpint(tally.objects_off_5px, ==, 0);
  g_assert_cmpint(1000 * tally.off_1px, <=, 5 * tally.pairs);
}

// A region that moves in little of its box (the walker's, at times: 3-9 %
// of the box moves) shows mostly what does not move, and its pictures
// correlate poorly at the walker's disparity (0.03-0.28): with such a
// match refused, the walker of 20 s at noise 1 had a valid object over
// its columns in 572 of its 599 frames; it is now in 595, and in 580 that
// object reads its depth within 1 px (pair_check::stands_for).
void test_sparse_mover_paired() {
  const pair_check::Tally tally = play_reported(RELDISP_SCENARIO_WALK, 20.0);
  g_test_message("measured in %d of %d frames", tally.measured[0],
                 tally.visible[0]);
  g_assert_cmpint(tally.visible[0], >, 500);
  g_assert_cmpint(100 * tally.measured[0], >=, 96 * tally.visible[0]);
  g_assert_cmpint(tally.off_5px, ==, 0);
}

// At the test source's default noise (2) the walker's left pair reads
// 48.0 px where it is at 42.5, 19.1 s in (frame 572), with confidence
// 0.18.  Objects below min_confidence are reported but not valid; with
// none withheld the wrong pair is reported.
void test_doubtful_withheld() {
  ReldispParams every;
  reldisp_params_init_defaults(&every);
  g_assert_cmpfloat(every.min_confidence, >, 0.0);
  const double noise = 2.0, seconds = 20.0;
  const pair_check::Tally withheld =
      play_reported(RELDISP_SCENARIO_WALK, seconds, noise);
  g_assert_cmpint(withheld.pairs, >, 900);
  g_assert_cmpint(withheld.off_5px, ==, 0);
  g_assert_cmpfloat(withheld.least_confidence, >=, every.min_confidence);
  every.min_confidence = 0.0;
  const pair_check::Tally all =
      play_reported(RELDISP_SCENARIO_WALK, seconds, noise, &every);
  g_assert_cmpint(all.off_5px, >, 0);
  g_assert_cmpfloat(all.least_confidence, <, 0.2);
}

// At noise 2, 1.2 s in (frame 36), the near figure cut by the left border
// is joined in the left view with a piece of the tape that runs 146 px
// further right, and paired with the right view's figure alone: its
// right-most pair reads 139 px for the tape's 12.7, with confidence 0.54.
// Only the strips inward of that extremity tell, matched over the whole
// disparity range: within 32 px of 139 the tape's stripes fit as well.
void test_crowd_far_alternative() {
  const pair_check::Tally tally =
      play_reported(RELDISP_SCENARIO_CROWD, 2.0, 2.0);
  g_assert_cmpint(tally.pairs, >, 50);
  g_assert_cmpint(tally.off_5px, ==, 0);
}

// The far waving figure's arm (5.5 px) and a walker passing beside it
// (8.9 px) are one region, whose two pairs are each one's: where the
// arm was followed at its depth before, its pair is an object of its own
// (1.5 s in, frames 46-48), where before only the walker's stood.  Over
// the first 2 s at noise 1 the figure is measured in 22 of its frames, 19
// before, with 322 pairs (312 before), the one off by more than 1 px the
// same as before: the walker's left-most pair where the arm meets it
// (8.7 px, frame 46; docs/limitations.md).
void test_crowd_arm_beside_a_walker() {
  const pair_check::Tally tally = play_reported(RELDISP_SCENARIO_CROWD, 2.0);
  g_test_message("the waving figure measured in %d of %d frames",
                 tally.measured[kWavingFigure], tally.visible[kWavingFigure]);
  g_assert_cmpint(tally.measured[kWavingFigure], >=, 21);
  g_assert_cmpint(tally.off_1px, <=, 1);
  g_assert_cmpint(tally.off_5px, ==, 0);
}

void test_crowd_truth() {
  ReldispSceneParams p;
  reldisp_scene_params_init_defaults(&p);
  p.scenario = RELDISP_SCENARIO_CROWD;
  ReldispScene *scene = reldisp_scene_new(&p, nullptr);
  g_assert_nonnull(scene);
  const double focal = reldisp_scene_focal_length(scene, 640);
  int in_view[RELDISP_SCENE_MAX_FIGURES] = {},
      hidden[RELDISP_SCENE_MAX_FIGURES] = {};
  int entering = 0;
  double nearest = INFINITY, farthest = 0.0;
  bool was_in[RELDISP_SCENE_MAX_FIGURES] = {};
  for (int i = 0; i < 20 * 30; i++) {
    ReldispSceneTruth t;
    g_assert_cmpint(reldisp_scene_truth(scene, i / 30.0, 640, 480, &t), ==,
                    RELDISP_OK);
    g_assert_cmpint(t.n_figures, ==, kCrowdFigures);
    // The tape at 3.5 m.
    g_assert_cmpfloat(std::fabs(t.band_disparity - focal * p.baseline / 3.5), <,
                      1e-6);
    std::set<int> ids;
    for (int k = 0; k < t.n_figures; k++) {
      const ReldispFigureTruth &f = t.figures[k];
      ids.insert(f.id);
      g_assert_cmpint(f.id, ==, k + 1);
      nearest = std::fmin(nearest, f.depth);
      farthest = std::fmax(farthest, f.depth);
      if (f.within_both_views) {
        in_view[k]++;
        // Wholly in both views: both extremities inside the left picture.
        g_assert_cmpfloat(f.leftmost_x[0], >=, 0.0);
        g_assert_cmpfloat(f.rightmost_x[0], <=, 640.0);
        entering += i > 0 && !was_in[k];
      }
      hidden[k] += f.occluded;
      was_in[k] = f.within_both_views;
    }
    g_assert_cmpuint(ids.size(), ==, kCrowdFigures);
  }
  reldisp_scene_free(scene);
  g_test_message("depths %.2f to %.2f m; %d entries into both views", nearest,
                 farthest, entering);
  g_assert_cmpfloat(nearest, <=, 1.5 + 1e-9);
  g_assert_cmpfloat(farthest, >=, 8.0 - 1e-9);
  // Figures enter and leave, and pass behind one another.
  g_assert_cmpint(entering, >=, 4);
  int sometimes_hidden = 0;
  for (int k = 0; k < kCrowdFigures; k++) {
    g_test_message("figure %d: in both views %d of 600 frames, occluded %d",
                   k + 1, in_view[k], hidden[k]);
    g_assert_cmpint(in_view[k], >, 0);
    sometimes_hidden += hidden[k] > 0 && hidden[k] < 600;
  }
  g_assert_cmpint(sometimes_hidden, >=, 3);
}

// Two textured boxes moving right under a thin tape that drops across the
// whole picture, close enough to them that growing the moving blocks joins
// all three; drawn at frame 0 or 1, the boxes shifted by disparity (px).
constexpr int kBandWidth = 640, kBandHeight = 480;
constexpr double kBoxes[2][2] = {{120, 200}, {400, 480}};
constexpr int kBoxTop = 118, kBoxBottom = 400, kTapeTop = 100;

void draw_tape_and_boxes(std::vector<uint8_t> &img, int frame, int disparity,
                         bool boxes) {
  img.assign(static_cast<size_t>(kBandWidth) * kBandHeight, 90);
  for (int y = 0; y < kBandHeight; y++)
    for (int x = 0; x < kBandWidth; x++) {
      uint8_t &v = img[static_cast<size_t>(y) * kBandWidth + x];
      // The tape: 8 px tall, 3 px lower in frame 1, rippling a little.
      const int top = kTapeTop + 3 * frame +
                      static_cast<int>(std::lround(2 * std::sin(x / 40.0)));
      if (y >= top && y < top + 8) v = 200;
      if (!boxes || y < kBoxTop || y >= kBoxBottom) continue;
      for (const auto &b : kBoxes) {
        const int shift = 3 * frame - disparity;
        if (x < b[0] + shift || x >= b[1] + shift) continue;
        const int u = x - shift;
        v = ((u / 6 + y / 6) & 1) ? 60 : 170;
      }
    }
}

// Both views of the tape (and the boxes) analysed: the second frame's result.
ReldispResult analyse_tape(bool boxes) {
  ReldispAnalyzer *a = reldisp_analyzer_new(nullptr, nullptr);
  g_assert_nonnull(a);
  std::vector<uint8_t> l, r;
  ReldispResult result;
  for (int frame = 0; frame < 2; frame++) {
    draw_tape_and_boxes(l, frame, 0, boxes);
    draw_tape_and_boxes(r, frame, 10, boxes);
    const ReldispPlane pl{l.data(), kBandWidth, kBandHeight, kBandWidth};
    const ReldispPlane pr{r.data(), kBandWidth, kBandHeight, kBandWidth};
    g_assert_cmpint(
        reldisp_analyzer_process(a, &pl, &pr, frame * 33333333, &result), ==,
        RELDISP_OK);
  }
  g_assert_cmpint(result.state, ==, RELDISP_FRAME_ANALYSED);
  reldisp_analyzer_free(a);
  return result;
}

// A long thin mover passing two others joins neither of them: each box is
// its own object, measured at its own extremities.
void test_tape_joins_nothing() {
  const ReldispResult r = analyse_tape(true);
  for (int c = 0; c < 2; c++) {
    g_assert_cmpuint(r.n_regions[c], ==, 2);
    const double shift = c == RELDISP_CAMERA_RIGHT ? -10.0 : 0.0;
    for (int k = 0; k < 2; k++) {
      const ReldispRegion &g = r.regions[c][k];
      // The box moved 3 px: its motion spans where it was and is.
      g_test_message("camera %d region %d: x %.1f-%.1f y %.1f-%.1f", c, k, g.x0,
                     g.x1, g.y0, g.y1);
      g_assert_cmpfloat(std::fabs(g.x0 - (kBoxes[k][0] + shift)), <=, 1.5);
      g_assert_cmpfloat(std::fabs(g.x1 - (kBoxes[k][1] + 3 + shift)), <=, 1.5);
    }
  }
  g_assert_cmpuint(r.n_objects, ==, 2);
  for (uint32_t k = 0; k < r.n_objects; k++) {
    g_assert_true(r.objects[k].valid);
    g_assert_cmpfloat(std::fabs(r.objects[k].raw_disparity - 10.0), <=, 1.0);
  }
}

// A tape that passes nothing is a mover itself, and is reported.
void test_lone_tape_is_a_region() {
  const ReldispResult r = analyse_tape(false);
  for (int c = 0; c < 2; c++) {
    g_assert_cmpuint(r.n_regions[c], ==, 1);
    g_assert_cmpfloat(r.regions[c][0].x1 - r.regions[c][0].x0, >, 600.0);
  }
}

}  // namespace

int main(int argc, char **argv) {
  g_test_init(&argc, &argv, nullptr);
  g_test_add_func("/crowd/no-gross-errors", test_no_gross_errors);
  g_test_add_func("/crowd/crowd-no-gross-pairs", test_crowd_no_gross_pairs);
  g_test_add_func("/crowd/cross-both-measured", test_cross_both_measured);
  g_test_add_func("/crowd/pairs-within-a-pixel",
                  test_crowd_pairs_within_a_pixel);
  g_test_add_func("/crowd/pairs-at-noise-2", test_crowd_pairs_at_noise_2);
  g_test_add_func("/crowd/figures-measured", test_crowd_figures_measured);
  g_test_add_func("/crowd/cameras-at-different-heights",
                  test_crowd_cameras_at_different_heights);
  g_test_add_func("/crowd/sparse-mover-paired", test_sparse_mover_paired);
  g_test_add_func("/crowd/doubtful-withheld", test_doubtful_withheld);
  g_test_add_func("/crowd/crowd-far-alternative", test_crowd_far_alternative);
  g_test_add_func("/crowd/arm-beside-a-walker", test_crowd_arm_beside_a_walker);
  g_test_add_func("/crowd/truth", test_crowd_truth);
  g_test_add_func("/crowd/tape-joins-nothing", test_tape_joins_nothing);
  g_test_add_func("/crowd/lone-tape-is-a-region", test_lone_tape_is_a_region);
  return g_test_run();
}
