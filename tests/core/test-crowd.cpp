// SPDX-License-Identifier: LGPL-2.1-or-later
//
// No gross errors: every extremity pair of the synthetic scenarios checked
// against what the scene shows at its column; and the crowd scenario's
// truth (ids, which figures are in view and unoccluded, the tape).

#include <glib.h>

#include <cmath>
#include <set>

#include "pair-check.hpp"
#include "reldisp-core.h"
#include "reldisp-scene.h"

namespace {

void test_no_gross_errors() {
  for (ReldispScenario s : {RELDISP_SCENARIO_WALK, RELDISP_SCENARIO_STAND,
                            RELDISP_SCENARIO_TWO, RELDISP_SCENARIO_CROSS}) {
    g_test_message("scenario %d:", static_cast<int>(s));
    const pair_check::Tally tally = pair_check::play(s, 10.0);
    g_test_message(
        "%d frames, %.2f valid objects a frame, %d pairs: %d off > 1 px, "
        "%d off > 5 px",
        tally.frames, tally.objects_per_frame(), tally.pairs, tally.off_1px,
        tally.off_5px);
    g_assert_cmpint(tally.pairs, >, 200);
    // A pair off by more than 5 px from everything at its column.
    g_assert_cmpint(tally.off_5px, ==, 0);
  }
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
    g_assert_cmpint(t.n_figures, ==, 6);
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
    g_assert_cmpuint(ids.size(), ==, 6);
  }
  reldisp_scene_free(scene);
  g_test_message("depths %.2f to %.2f m; %d entries into both views", nearest,
                 farthest, entering);
  g_assert_cmpfloat(nearest, <=, 1.5 + 1e-9);
  g_assert_cmpfloat(farthest, >=, 8.0 - 1e-9);
  // Figures enter and leave, and pass behind one another.
  g_assert_cmpint(entering, >=, 4);
  int sometimes_hidden = 0;
  for (int k = 0; k < 6; k++) {
    g_test_message("figure %d: in both views %d of 600 frames, occluded %d",
                   k + 1, in_view[k], hidden[k]);
    g_assert_cmpint(in_view[k], >, 0);
    sometimes_hidden += hidden[k] > 0 && hidden[k] < 600;
  }
  g_assert_cmpint(sometimes_hidden, >=, 3);
}

}  // namespace

int main(int argc, char **argv) {
  g_test_init(&argc, &argv, nullptr);
  g_test_add_func("/crowd/no-gross-errors", test_no_gross_errors);
  g_test_add_func("/crowd/truth", test_crowd_truth);
  return g_test_run();
}
