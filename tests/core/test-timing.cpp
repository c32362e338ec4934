// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Free-running cameras: each exposes on its own clock, so the two frames of
// a stereo pair are apart in time, and a mover going sideways shows a false
// disparity of (its image speed) x (the skew).  The `sideways` scene (one
// figure crossing at 2 m, 0.8 m/s: 22.17 px at 640x480, 60 degrees, 8 cm)
// rendered for each camera at its own exposure times.

#include <glib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "reldisp-core.h"
#include "reldisp-scene.h"
#include "scene-truth.hpp"
#include "time-offset.hpp"

namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kLeftFps = 30.0;

struct Timing {
  double right_fps = kLeftFps;
  double skew = 0.0;  // s: the right camera exposes this much later
  // The right frames' timestamps say when they were exposed; false: they
  // are stamped as if exposed with the left ones (stamped on arrival).
  bool stamped_with_skew = true;
};

struct Errors {
  int outputs = 0;
  int fresh = 0;  // output frames with a new frame from both cameras
  int valid = 0;
  int off_1px = 0;
  int off_5px = 0;
  double median = 0.0;
  bool estimate_known = false;
  double estimate = 0.0;   // s
  double known_at = -1.0;  // s
};

// Plays seconds of the scene; errors are counted from measure_from on.
Errors play(const Timing &timing, double seconds, double measure_from,
            const ReldispParams *params = nullptr) {
  ReldispSceneParams sp;
  reldisp_scene_params_init_defaults(&sp);
  sp.scenario = RELDISP_SCENARIO_SIDEWAYS;
  sp.noise = 1.0;
  ReldispScene *scene = reldisp_scene_new(&sp, nullptr);
  ReldispAnalyzer *analyzer = reldisp_analyzer_new(params, nullptr);
  g_assert_nonnull(scene);
  g_assert_nonnull(analyzer);
  std::vector<uint8_t> l(kWidth * kHeight), r(kWidth * kHeight);
  std::vector<double> errors;
  Errors e;
  long last_right = -1;
  const int n = static_cast<int>(seconds * kLeftFps);
  for (int i = 0; i < n; i++) {
    // The output frame of the left camera's frame i: the right camera's
    // newest frame exposed before the end of the left's frame period is
    // paired with it, as an aggregator pairs by running time.
    const double t = i / kLeftFps;
    const long j = static_cast<long>(std::floor(
        (t + 1.0 / kLeftFps - timing.skew) * timing.right_fps - 1e-9));
    const double tr = j / timing.right_fps + timing.skew;
    const bool right_fresh = j != last_right && j >= 0;
    g_assert_cmpint(reldisp_scene_render(scene, RELDISP_CAMERA_LEFT, t, kWidth,
                                         kHeight, l.data(), kWidth, nullptr, 0),
                    ==, RELDISP_OK);
    if (right_fresh)
      g_assert_cmpint(
          reldisp_scene_render(scene, RELDISP_CAMERA_RIGHT, tr, kWidth, kHeight,
                               r.data(), kWidth, nullptr, 0),
          ==, RELDISP_OK);
    last_right = right_fresh ? j : last_right;
    const ReldispPlane pl{l.data(), kWidth, kHeight, kWidth};
    const ReldispPlane pr{r.data(), kWidth, kHeight, kWidth};
    const int64_t left_ns = std::llround(t * 1e9);
    const int64_t right_ns =
        timing.stamped_with_skew ? std::llround(tr * 1e9) : left_ns;
    const ReldispCameraFrame left{&pl, left_ns, nullptr, 0};
    const ReldispCameraFrame right{right_fresh ? &pr : nullptr, right_ns,
                                   nullptr, 0};
    ReldispResult result;
    g_assert_cmpint(reldisp_analyzer_process_cameras(analyzer, &left, &right,
                                                     left_ns, &result),
                    ==, RELDISP_OK);
    const ReldispAlignment &a = result.alignment;
    if (a.time_offset_known && e.known_at < 0) e.known_at = t;
    e.estimate_known = a.time_offset_known;
    e.estimate = a.time_offset_estimate_ns * 1e-9;
    if (t < measure_from) continue;
    e.outputs++;
    e.fresh += result.state == RELDISP_FRAME_ANALYSED;
    if (result.n_objects == 0 || !result.objects[0].valid) continue;
    ReldispSceneTruth truth;
    g_assert_cmpint(reldisp_scene_truth(scene, t, kWidth, kHeight, &truth), ==,
                    RELDISP_OK);
    const ReldispObject &o = result.objects[0];
    const double err =
        std::fabs(o.raw_disparity - truth_disparity(o, truth.figures[0]));
    e.valid++;
    e.off_1px += err > 1.0;
    e.off_5px += err > 5.0;
    errors.push_back(err);
  }
  if (!errors.empty()) e.median = median_error(errors);
  reldisp_analyzer_free(analyzer);
  reldisp_scene_free(scene);
  return e;
}

void report(const char *what, const Errors &e) {
  g_test_message(
      "%s: %d of %d fresh pairs valid (%d outputs); median error %.3f px; "
      "off by > 1 px: %d, > 5 px: %d; offset estimate %s %.2f ms (known at "
      "%.1f s)",
      what, e.valid, e.fresh, e.outputs, e.median, e.off_1px, e.off_5px,
      e.estimate_known ? "known" : "not known", e.estimate * 1e3, e.known_at);
}

// Skews the timestamps tell: corrected by each object's image speed.
void test_skew_from_timestamps() {
  for (double skew : {0.0, 0.008, 1.0 / 60.0, 0.025}) {
    Timing timing;
    timing.skew = skew;
    const Errors e = play(timing, 12.0, 1.0);
    char what[64];
    g_snprintf(what, sizeof(what), "skew %.1f ms", skew * 1e3);
    report(what, e);
    g_assert_cmpfloat(e.median, <=, 0.5);
    // Each extremity is moved by its own side's speed, so a walker's
    // swinging limbs do not make its widths disagree: only the frames at
    // its turns, where the correction is not known, are refused.
    g_assert_cmpint(e.valid * 10, >=, e.outputs * 9);
    // No gross errors from the correction itself (a figure at a turn),
    // and few pairs off by a pixel.
    g_assert_cmpint(e.off_5px, ==, 0);
    g_assert_cmpint(e.off_1px * 20, <=, e.valid);
  }
}

// Timestamps with no skew in them (both stamped on arrival): the offset is
// estimated from the data, and used.
void test_skew_estimated() {
  Timing timing;
  timing.skew = 1.0 / 60.0;
  timing.stamped_with_skew = false;
  const Errors e = play(timing, 20.0, 10.0);
  report("skew 16.7 ms, not in the timestamps", e);
  g_assert_true(e.estimate_known);
  g_assert_cmpfloat(e.known_at, <=, 10.0);
  g_assert_cmpfloat(std::fabs(e.estimate - timing.skew), <=, 0.002);
  g_assert_cmpfloat(e.median, <=, 0.5);
  g_assert_cmpint(e.off_5px, ==, 0);

  // Locked: with estimation off the given offset is used as it is.
  ReldispParams p;
  reldisp_params_init_defaults(&p);
  p.estimate_time_offset = 0;
  p.time_offset_ns = std::llround(timing.skew * 1e9);
  const Errors locked = play(timing, 12.0, 1.0, &p);
  report("skew 16.7 ms, time_offset set and locked", locked);
  g_assert_cmpfloat(locked.median, <=, 0.5);
}

// Cameras at different rates: every fresh pair is measured, with the
// right camera's extremities brought to the left camera's instant.
void test_different_rates() {
  for (double fps : {15.0, 25.0, 29.97}) {
    Timing timing;
    timing.right_fps = fps;
    const Errors e = play(timing, 12.0, 1.0);
    char what[64];
    g_snprintf(what, sizeof(what), "right camera at %.2f fps", fps);
    report(what, e);
    // The faster camera's frames are differenced against its frame nearest
    // the slower one's reference, so both differences span about one
    // interval: as accurate as equal rates, and only the turns refused.
    g_assert_cmpfloat(e.median, <=, 0.15);
    g_assert_cmpint(e.valid * 20, >=, e.fresh * 19);
    g_assert_cmpint(e.off_5px, ==, 0);
    g_assert_cmpint(e.off_1px * 50, <=, e.valid);
  }
}

// An aggregator offers a frame it could not pair again with the other
// camera's next one: analysed as the current frame, it gives what the
// plain sequence gives.
void test_unpaired_frame_offered_again() {
  ReldispSceneParams sp;
  reldisp_scene_params_init_defaults(&sp);
  sp.scenario = RELDISP_SCENARIO_SIDEWAYS;
  ReldispScene *scene = reldisp_scene_new(&sp, nullptr);
  ReldispAnalyzer *offered = reldisp_analyzer_new(nullptr, nullptr);
  ReldispAnalyzer *plain = reldisp_analyzer_new(nullptr, nullptr);
  g_assert_nonnull(scene);
  std::vector<uint8_t> l(kWidth * kHeight), r(kWidth * kHeight);
  const ReldispPlane pl{l.data(), kWidth, kHeight, kWidth};
  const ReldispPlane pr{r.data(), kWidth, kHeight, kWidth};
  // The right camera exposes 25 ms after the left: the left frame alone is
  // nearer the right camera's reference than the left's own reference is,
  // so it is held, and must not then become its own reference.
  constexpr double kSkew = 0.025;
  auto render = [&](double t) {
    g_assert_cmpint(reldisp_scene_render(scene, RELDISP_CAMERA_LEFT, t, kWidth,
                                         kHeight, l.data(), kWidth, nullptr, 0),
                    ==, RELDISP_OK);
    g_assert_cmpint(
        reldisp_scene_render(scene, RELDISP_CAMERA_RIGHT, t + kSkew, kWidth,
                             kHeight, r.data(), kWidth, nullptr, 0),
        ==, RELDISP_OK);
  };
  auto process = [](ReldispAnalyzer *a, const ReldispPlane *left,
                    const ReldispPlane *right, double t,
                    ReldispResult *result) {
    const int64_t ns = std::llround(t * 1e9);
    const ReldispCameraFrame lf{left, ns, nullptr, 0};
    const ReldispCameraFrame rf{right, std::llround((t + kSkew) * 1e9), nullptr,
                                0};
    g_assert_cmpint(reldisp_analyzer_process_cameras(a, &lf, &rf, ns, result),
                    ==, RELDISP_OK);
  };
  ReldispResult a, b;
  for (int i = 0; i < 12; i++) {
    const double t = 1.0 + i / kLeftFps;
    render(t);
    if (i % 3 == 2) {
      // The left frame comes first, alone; the right one a little later,
      // when the same left frame is offered again.
      process(offered, &pl, nullptr, t, &a);
      g_assert_cmpint(a.state, ==, RELDISP_FRAME_STALE);
    }
    process(offered, &pl, &pr, t, &a);
    process(plain, &pl, &pr, t, &b);
    g_assert_cmpint(a.state, ==, b.state);
    g_assert_cmpint(a.n_objects, ==, b.n_objects);
    for (uint32_t k = 0; k < a.n_objects; k++) {
      g_assert_cmpint(a.objects[k].valid, ==, b.objects[k].valid);
      g_assert_cmpfloat(a.objects[k].raw_disparity, ==,
                        b.objects[k].raw_disparity);
    }
  }
  // The walker was measured, not merely nothing in both.
  g_assert_cmpint(b.n_objects, >=, 1);
  g_assert_true(b.objects[0].valid);
  reldisp_analyzer_free(offered);
  reldisp_analyzer_free(plain);
  reldisp_scene_free(scene);
}

// One track's samples: a mover walking right at one depth for 5 s, then,
// after gap_s unmeasured, another mover walking left at another depth (a
// track carried through frames where two movers were one region, out on
// the one behind).  Both stamped together: no offset at all.
reldisp::TimeOffsetEstimator::Estimate fit_track_that_changes(double gap_s) {
  reldisp::TimeOffsetEstimator estimator;
  const double dt = 1.0 / 30.0;
  double t = 0.0;
  for (int stretch = 0; stretch < 2; stretch++) {
    const double speed = stretch ? -80.0 : 60.0;
    const double disparity = stretch ? 6.8 : 11.5;
    for (int i = 0; i < 150; i++, t += dt) {
      // The speed sways with the stride, the disparity with the noise.
      const double sway = 15.0 * std::sin(0.4 * i);
      const double noise = (i % 2 ? 0.1 : -0.1);
      estimator.add(4, t, speed + sway, disparity + noise, 0.0);
    }
    t += gap_s;
  }
  estimator.refit();
  return estimator.estimate();
}

// The two stretches are not one mover's: their difference in depth over
// their difference in speed is no time offset.
void test_track_changes_mover() {
  const auto apart = fit_track_that_changes(3.5);
  const auto joined = fit_track_that_changes(0.0);
  g_test_message(
      "offset from a track that changed movers: %s %.1f ms "
      "(taken as one mover's: %s %.1f ms)",
      apart.known ? "known" : "not known", apart.offset * 1e3,
      joined.known ? "known" : "not known", joined.offset * 1e3);
  g_assert_true(!apart.known || std::fabs(apart.offset) < 0.002);
  // Taken as one mover's, the depth change reads as an offset: what the
  // gap guards against.
  g_assert_true(joined.known);
  g_assert_cmpfloat(std::fabs(joined.offset), >, 0.02);
}

}  // namespace

int main(int argc, char **argv) {
  g_test_init(&argc, &argv, nullptr);
  g_test_add_func("/timing/skew-from-timestamps", test_skew_from_timestamps);
  g_test_add_func("/timing/skew-estimated", test_skew_estimated);
  g_test_add_func("/timing/different-rates", test_different_rates);
  g_test_add_func("/timing/unpaired-frame-offered-again",
                  test_unpaired_frame_offered_again);
  g_test_add_func("/timing/track-changes-mover", test_track_changes_mover);
  return g_test_run();
}
