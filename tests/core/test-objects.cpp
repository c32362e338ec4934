// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Several objects, their ids, smoothing, calibration and the alignment
// estimates, measured on the synthetic scene against its ground truth.

#include <glib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <vector>

#include "reldisp-core.h"
#include "reldisp-scene.h"
#include "scene-truth.hpp"
#include "synthetic-stereo.hpp"

namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kFps = 30.0;

struct Frame {
  ReldispResult result;
  ReldispSceneTruth truth;
};

// Runs a scenario through an analyzer for the given time and keeps every
// analysed frame with its truth.
class Run {
 public:
  Run(const ReldispSceneParams &scene, const ReldispParams &params) {
    scene_ = reldisp_scene_new(&scene, nullptr);
    g_assert_nonnull(scene_);
    analyzer_ = reldisp_analyzer_new(&params, nullptr);
    g_assert_nonnull(analyzer_);
  }
  ~Run() {
    reldisp_scene_free(scene_);
    reldisp_analyzer_free(analyzer_);
  }
  ReldispAnalyzer *analyzer() { return analyzer_; }

  void play(double seconds) {
    RenderedPair views(kWidth, kHeight);
    const int n = static_cast<int>(seconds * kFps);
    for (int i = 0; i < n; i++, frame_++) {
      const double t = frame_ / kFps;
      Frame f;
      views.analyse(scene_, analyzer_, t, static_cast<int64_t>(t * 1e9 + 0.5),
                    f.result);
      g_assert_cmpint(reldisp_scene_truth(scene_, t, kWidth, kHeight, &f.truth),
                      ==, RELDISP_OK);
      if (f.result.state == RELDISP_FRAME_ANALYSED) frames.push_back(f);
    }
  }

  std::vector<Frame> frames;

 private:
  ReldispScene *scene_ = nullptr;
  ReldispAnalyzer *analyzer_ = nullptr;
  int frame_ = 0;
};

ReldispSceneParams scene_params(ReldispScenario scenario) {
  ReldispSceneParams p;
  reldisp_scene_params_init_defaults(&p);
  p.scenario = scenario;
  p.noise = 1.0;
  return p;
}

ReldispParams analyzer_params() {
  ReldispParams p;
  reldisp_params_init_defaults(&p);
  return p;
}

uint32_t majority_id(const std::vector<uint32_t> &ids) {
  std::map<uint32_t, int> count;
  for (uint32_t id : ids) count[id]++;
  uint32_t best = 0;
  int most = 0;
  for (const auto &[id, n] : count)
    if (n > most) {
      most = n;
      best = id;
    }
  return best;
}

// ---------------------------------------------------------------------------

void test_two_figures() {
  Run run(scene_params(RELDISP_SCENARIO_TWO), analyzer_params());
  run.play(10.0);
  int both = 0;
  std::vector<double> errors[2];
  std::vector<uint32_t> ids[2];
  for (const Frame &f : run.frames) {
    g_assert_cmpint(f.truth.n_figures, ==, 2);
    const ReldispObject *o[2];
    for (int k = 0; k < 2; k++) {
      o[k] = object_of(f.result, f.truth.figures[k]);
      if (!o[k] || !o[k]->valid) continue;
      errors[k].push_back(std::fabs(
          o[k]->disparity - truth_disparity(*o[k], f.truth.figures[k])));
      ids[k].push_back(o[k]->id);
    }
    both += o[0] && o[1] && o[0]->valid && o[1]->valid && o[0] != o[1];
  }
  const int n = static_cast<int>(run.frames.size());
  g_test_message("two: both figures measured in %d of %d frames", both, n);
  g_assert_cmpint(both, >=, n * 8 / 10);
  for (int k = 0; k < 2; k++) {
    const double e = median_error(errors[k]);
    const uint32_t id = majority_id(ids[k]);
    const auto held = std::count(ids[k].begin(), ids[k].end(), id);
    g_test_message("figure %d: median |error| %.3f px, id %u in %ld of %zu", k,
                   e, id, static_cast<long>(held), ids[k].size());
    g_assert_cmpfloat(e, <=, 0.5);
    g_assert_cmpfloat(static_cast<double>(held), >=, 0.9 * ids[k].size());
  }
  g_assert_cmpuint(majority_id(ids[0]), !=, majority_id(ids[1]));

  // Confidence: none for what is not measured, some for what is, less
  // with one pair than the most with two.
  std::vector<double> one_pair, two_pairs;
  for (const Frame &f : run.frames)
    for (uint32_t i = 0; i < f.result.n_objects; i++) {
      const ReldispObject &o = f.result.objects[i];
      if (!o.valid) {
        g_assert_cmpfloat(o.confidence, ==, 0.0);
        continue;
      }
      g_assert_cmpfloat(o.confidence, >, 0.0);
      g_assert_cmpfloat(o.confidence, <=, 1.0);
      (o.leftmost_valid && o.rightmost_valid ? two_pairs : one_pair)
          .push_back(o.confidence);
    }
  g_assert_false(two_pairs.empty());
  const double most = *std::max_element(two_pairs.begin(), two_pairs.end());
  g_test_message(
      "confidence: median %.3f with two pairs (%zu), %.3f with one "
      "(%zu)",
      median_error(two_pairs), two_pairs.size(),
      one_pair.empty() ? 0.0 : median_error(one_pair), one_pair.size());
  for (double c : one_pair) g_assert_cmpfloat(c, <=, 0.7 * most + 1e-9);
  g_assert_cmpfloat(median_error(two_pairs), >=, 0.5);
}

void test_crossing_keeps_ids() {
  Run run(scene_params(RELDISP_SCENARIO_CROSS), analyzer_params());
  run.play(8.0);
  // Ids from the first 1.5 s, when the figures are far apart.
  std::vector<uint32_t> early[2];
  for (const Frame &f : run.frames) {
    if (f.result.timestamp_ns > 1500000000) break;
    for (int k = 0; k < 2; k++)
      if (const ReldispObject *o = object_of(f.result, f.truth.figures[k]))
        early[k].push_back(o->id);
  }
  const uint32_t id[2] = {majority_id(early[0]), majority_id(early[1])};
  g_assert_cmpuint(id[0], !=, id[1]);
  int swapped = 0, kept[2] = {0, 0}, seen_after[2] = {0, 0};
  for (const Frame &f : run.frames) {
    const bool after_first_crossing = f.result.timestamp_ns > 2600000000;
    for (int k = 0; k < 2; k++) {
      const ReldispObject *o = object_of(f.result, f.truth.figures[k]);
      if (!o) continue;
      swapped += o->id == id[1 - k];
      if (after_first_crossing) {
        seen_after[k]++;
        kept[k] += o->id == id[k];
      }
    }
  }
  g_test_message(
      "crossing: ids %u and %u, %d frames with the other's id; "
      "after the first crossing kept in %d of %d and %d of %d",
      id[0], id[1], swapped, kept[0], seen_after[0], kept[1], seen_after[1]);
  g_assert_cmpint(swapped, <=, 6);
  for (int k = 0; k < 2; k++) {
    g_assert_cmpint(seen_after[k], >, 30);
    g_assert_cmpint(kept[k], >=, seen_after[k] * 7 / 10);
  }
}

// The nearest valid object's disparity and its truth, frame by frame; NAN
// where there is none.
struct Series {
  std::vector<double> measured, truth;
};

Series nearest_series(const Run &run) {
  Series s;
  for (const Frame &f : run.frames) {
    const ReldispResult &r = f.result;
    const bool valid = r.n_objects > 0 && r.objects[0].valid;
    s.measured.push_back(valid ? r.objects[0].disparity : NAN);
    s.truth.push_back(valid ? truth_disparity(r.objects[0], f.truth.figures[0])
                            : f.truth.figures[0].disparity);
  }
  return s;
}

// Frame-to-frame jitter: the deviation of the change of the error between
// consecutive measured frames.
double jitter(const Series &s) {
  std::vector<double> steps;
  for (size_t i = 1; i < s.measured.size(); i++) {
    if (std::isnan(s.measured[i]) || std::isnan(s.measured[i - 1])) continue;
    steps.push_back((s.measured[i] - s.truth[i]) -
                    (s.measured[i - 1] - s.truth[i - 1]));
  }
  double mean = 0.0;
  for (double v : steps) mean += v;
  mean /= steps.size();
  double var = 0.0;
  for (double v : steps) var += (v - mean) * (v - mean);
  return std::sqrt(var / steps.size());
}

// The shift (frames) that best lines the measurement up with the truth
// within window frames of frame centre.
int best_lag(const Series &s, size_t centre, int window) {
  int best = 0;
  double best_error = INFINITY;
  for (int lag = -6; lag <= 6; lag++) {
    double sum = 0.0;
    int n = 0;
    for (int k = -window; k <= window; k++) {
      const long i = static_cast<long>(centre) + k;
      const long j = i - lag;
      if (i < 0 || j < 0 || i >= static_cast<long>(s.measured.size()) ||
          j >= static_cast<long>(s.truth.size()) || std::isnan(s.measured[i]))
        continue;
      sum += std::fabs(s.measured[i] - s.truth[j]);
      n++;
    }
    if (n > window && sum / n < best_error) {
      best_error = sum / n;
      best = lag;
    }
  }
  return best;
}

void test_smoothing() {
  ReldispParams raw = analyzer_params();
  ReldispParams smooth = raw;
  smooth.smoothing = 0.25;
  Run a(scene_params(RELDISP_SCENARIO_WALK), raw);
  Run b(scene_params(RELDISP_SCENARIO_WALK), smooth);
  a.play(12.5);
  b.play(12.5);
  const Series sa = nearest_series(a), sb = nearest_series(b);
  const double ja = jitter(sa), jb = jitter(sb);
  g_test_message(
      "walk: frame-to-frame jitter %.3f px raw, %.3f px smoothed "
      "(%.2fx down)",
      ja, jb, ja / jb);
  // A walker's disparity moves, and the filter opens up with its speed:
  // what it takes out is mostly the raw value's rare misreads (a frame a
  // few px off), and the fewer the analyzer lets through, the less there
  // is to take out.  Since an agreeing pair the pictures place further off
  // is dropped there are few left (raw jitter 0.25 px, was 0.49, when the
  // filter took it to 0.31), and what the smoothed value has is mostly its
  // lag where the walker turns at 0.7 m (up to 4 px for 6 frames at 6 and
  // 12 s, as before).  So the smoothed jitter is held to an amount, and to
  // little more than the raw one.
  g_assert_cmpfloat(jb, <=, 0.4);
  g_assert_cmpfloat(jb, <=, ja + 0.1);
  // At rest (a figure standing, waving an arm) the filter is closed and
  // takes out the extremities' noise itself.
  Run c(scene_params(RELDISP_SCENARIO_STAND), raw);
  Run d(scene_params(RELDISP_SCENARIO_STAND), smooth);
  c.play(12.5);
  d.play(12.5);
  const double jc = jitter(nearest_series(c)), jd = jitter(nearest_series(d));
  g_test_message("stand: jitter %.3f px raw, %.3f px smoothed (%.2fx down)", jc,
                 jd, jc / jd);
  g_assert_cmpfloat(jc / jd, >=, 2.5);
  // The raw value is kept beside the smoothed one.
  int smoothed = 0;
  for (const Frame &f : b.frames)
    if (f.result.n_objects && f.result.objects[0].valid) {
      g_assert_true(f.result.objects[0].smoothed);
      smoothed +=
          f.result.objects[0].raw_disparity != f.result.objects[0].disparity;
    }
  g_assert_cmpint(smoothed, >, 0);
  // Turnarounds at 3, 6, 9 and 12 s (the far and the near end).
  for (double t : {3.0, 6.0, 9.0, 12.0}) {
    const size_t centre = static_cast<size_t>(t * kFps) - 1;
    const int lag = best_lag(sb, centre, 15);
    g_test_message("turnaround at %.0f s: smoothed lags %d frames", t, lag);
    g_assert_cmpint(std::abs(lag), <=, 1);
  }
}

// Median metric distance of the nearest valid object, with the analyzer's
// parameters taken from a calibrated analyzer.
double median_distance(const ReldispParams &params, double distance) {
  ReldispSceneParams scene = scene_params(RELDISP_SCENARIO_STAND);
  scene.convergence = 1.0;
  scene.distance = distance;
  Run run(scene, params);
  run.play(1.5);
  std::vector<double> d;
  for (const Frame &f : run.frames)
    if (f.result.n_objects && f.result.objects[0].valid &&
        f.result.objects[0].has_distance)
      d.push_back(f.result.objects[0].distance);
  g_assert_cmpuint(d.size(), >=, 10);
  return median_error(d);
}

void calibrate_at(Run &run, double distance, ReldispCalibration &c) {
  g_assert_cmpint(reldisp_analyzer_calibrate(run.analyzer(), distance, &c), ==,
                  RELDISP_OK);
  g_test_message("calibrated at %.1f m on %.2f px: scale %.3f, offset %.3f",
                 distance, c.disparity, c.distance_scale, c.disparity_offset);
}

// Toed-in cameras with a known baseline and field of view: one call at 2 m
// finds the disparity offset.
void test_calibrate_convergent_cameras() {
  ReldispParams p = analyzer_params();
  p.baseline = 0.08;
  p.hfov = 60.0;
  p.smoothing = 0.25;
  const double before = median_distance(p, 2.0);
  ReldispSceneParams scene = scene_params(RELDISP_SCENARIO_STAND);
  scene.convergence = 1.0;
  scene.distance = 2.0;
  Run run(scene, p);
  run.play(1.5);
  ReldispCalibration c;
  calibrate_at(run, 2.0, c);
  g_assert_true(c.solved_offset);
  g_assert_false(c.solved_scale);
  g_assert_cmpuint(c.points, ==, 1);
  ReldispParams calibrated;
  reldisp_analyzer_get_params(run.analyzer(), &calibrated);
  g_assert_cmpfloat(calibrated.disparity_offset, ==, c.disparity_offset);
  g_test_message("uncalibrated: %.3f m at 2 m", before);
  g_assert_cmpfloat(std::fabs(before - 2.0) / 2.0, >, 0.1);
  for (double z : {1.0, 1.5, 2.0, 3.0, 4.0}) {
    const double d = median_distance(calibrated, z);
    g_test_message("at %.1f m: %.3f m (%+.1f %%)", z, d, 100 * (d - z) / z);
    g_assert_cmpfloat(std::fabs(d - z) / z, <=, 0.03);
  }
}

// Plays a scene through an analyzer that is kept (the calibration points
// live in it), after a reset: the object has moved to another distance.
void play_on(ReldispAnalyzer *a, const ReldispSceneParams &scene,
             double seconds) {
  ReldispScene *s = reldisp_scene_new(&scene, nullptr);
  g_assert_nonnull(s);
  RenderedPair views(kWidth, kHeight);
  ReldispResult res;
  reldisp_analyzer_reset(a);
  for (int i = 0; i < static_cast<int>(seconds * kFps); i++) {
    const double t = i / kFps;
    views.analyse(s, a, t, static_cast<int64_t>(t * 1e9), res);
  }
  reldisp_scene_free(s);
}

// Nothing known: the first call solves the scale, a second one at another
// distance the scale and the offset together.
void test_calibrate_two_points() {
  ReldispParams p = analyzer_params();
  p.smoothing = 0.25;
  ReldispSceneParams scene = scene_params(RELDISP_SCENARIO_STAND);
  scene.convergence = 1.0;
  ReldispAnalyzer *a = reldisp_analyzer_new(&p, nullptr);
  ReldispCalibration c;

  // Nothing seen yet: not ready, and a distance that is not positive is
  // refused; neither changes the parameters.
  g_assert_cmpint(reldisp_analyzer_calibrate(a, 1.5, &c), ==,
                  RELDISP_ERROR_NOT_READY);
  g_assert_cmpstr(reldisp_analyzer_last_error(a), !=, "");
  scene.distance = 1.5;
  play_on(a, scene, 1.5);
  g_assert_cmpint(reldisp_analyzer_calibrate(a, -1.0, &c), ==,
                  RELDISP_ERROR_INVALID_ARGUMENT);
  ReldispParams unchanged;
  reldisp_analyzer_get_params(a, &unchanged);
  g_assert_cmpfloat(unchanged.distance_scale, ==, 0.0);

  g_assert_cmpint(reldisp_analyzer_calibrate(a, 1.5, &c), ==, RELDISP_OK);
  g_assert_true(c.solved_scale);
  g_assert_false(c.solved_offset);
  g_assert_cmpuint(c.points, ==, 1);

  scene.distance = 3.0;
  play_on(a, scene, 1.5);
  g_assert_cmpint(reldisp_analyzer_calibrate(a, 3.0, &c), ==, RELDISP_OK);
  g_test_message("two points: scale %.3f, offset %.3f", c.distance_scale,
                 c.disparity_offset);
  g_assert_cmpuint(c.points, ==, 2);
  g_assert_true(c.solved_scale && c.solved_offset);
  ReldispParams calibrated;
  reldisp_analyzer_get_params(a, &calibrated);
  reldisp_analyzer_free(a);
  for (double z : {1.0, 2.0, 3.0, 4.0}) {
    const double d = median_distance(calibrated, z);
    g_test_message("at %.1f m: %.3f m (%+.1f %%)", z, d, 100 * (d - z) / z);
    g_assert_cmpfloat(std::fabs(d - z) / z, <=, 0.03);
  }
}

void test_vertical_offset_estimate() {
  ReldispSceneParams scene = scene_params(RELDISP_SCENARIO_WALK);
  scene.vertical_shift = 6.0;
  Run run(scene, analyzer_params());
  run.play(4.0);
  const ReldispAlignment &al = run.frames.back().result.alignment;
  g_test_message("vertical offset estimate %.2f px from %u samples",
                 al.vertical_offset, al.vertical_offset_samples);
  g_assert_true(al.vertical_offset_known);
  // The right view lies 6 px lower: left minus right is -6.
  g_assert_cmpfloat(std::fabs(al.vertical_offset + 6.0), <=, 1.0);

  Run straight(scene_params(RELDISP_SCENARIO_WALK), analyzer_params());
  straight.play(4.0);
  g_assert_cmpfloat(
      std::fabs(straight.frames.back().result.alignment.vertical_offset), <=,
      1.0);
}

// Once known, the estimate (as of the frame before) is what a frame is
// matched with, unless estimate_vertical_offset is off; at another frame
// size it is forgotten, being in pixels of the old one.
void test_vertical_offset_used() {
  ReldispSceneParams scene = scene_params(RELDISP_SCENARIO_WALK);
  scene.vertical_shift = 6.0;
  for (int estimating = 0; estimating < 2; estimating++) {
    ReldispParams params = analyzer_params();
    params.estimate_vertical_offset = estimating;
    params.vertical_offset = -1.5;
    Run run(scene, params);
    run.play(4.0);
    const size_t n = run.frames.size();
    g_assert_cmpuint(n, >, 100);
    const ReldispAlignment &before = run.frames[n - 2].result.alignment;
    const ReldispAlignment &last = run.frames[n - 1].result.alignment;
    g_assert_true(before.vertical_offset_known);
    g_assert_cmpfloat(std::fabs(before.vertical_offset + 6.0), <=, 1.0);
    g_assert_cmpfloat(last.vertical_offset_used, ==,
                      estimating ? before.vertical_offset : -1.5);
    // Matched with the cameras' own offset, the walker's pairs stand.
    int valid = 0;
    for (size_t k = n - 60; k < n; k++)
      valid += run.frames[k].result.n_objects > 0 &&
               run.frames[k].result.objects[0].valid;
    g_test_message("estimating %d: valid in %d of the last 60 frames",
                   estimating, valid);
    g_assert_cmpint(valid, >=, 54);

    ReldispSceneParams small_scene = scene;
    ReldispScene *small = reldisp_scene_new(&small_scene, nullptr);
    g_assert_nonnull(small);
    RenderedPair views(kWidth / 2, kHeight / 2);
    ReldispResult r;
    for (int i = 0; i < 2; i++) {
      const double t = 5.0 + i / kFps;
      views.analyse(small, run.analyzer(), t,
                    static_cast<int64_t>(t * 1e9 + 0.5), r);
    }
    g_assert_cmpint(r.state, ==, RELDISP_FRAME_ANALYSED);
    g_assert_false(r.alignment.vertical_offset_known);
    g_assert_cmpfloat(r.alignment.vertical_offset_used, ==, -1.5);
    reldisp_scene_free(small);
  }
}

// Toed-in cameras (2 degrees) and a mover at 5 m: even the farthest mover's
// disparity is negative, so the toe-in is certain, and the estimate is that
// disparity.
void test_far_disparity() {
  ReldispSceneParams scene = scene_params(RELDISP_SCENARIO_STAND);
  scene.convergence = 2.0;
  scene.distance = 5.0;
  Run run(scene, analyzer_params());
  run.play(4.0);
  std::vector<double> truth;
  for (const Frame &f : run.frames)
    truth.push_back(f.truth.figures[0].disparity);
  const ReldispAlignment &al = run.frames.back().result.alignment;
  g_test_message("far disparity %.2f px from %u samples (truth %.2f px)",
                 al.far_disparity, al.far_samples, median_error(truth));
  g_assert_true(al.far_known);
  g_assert_cmpfloat(al.far_disparity, <, 0.0);
  g_assert_cmpfloat(std::fabs(al.far_disparity - median_error(truth)), <=, 1.5);

  Run parallel(scene_params(RELDISP_SCENARIO_STAND), analyzer_params());
  parallel.play(4.0);
  g_assert_cmpfloat(parallel.frames.back().result.alignment.far_disparity, >,
                    0.0);
}

}  // namespace

int main(int argc, char **argv) {
  g_test_init(&argc, &argv, nullptr);
  g_test_add_func("/objects/two-figures", test_two_figures);
  g_test_add_func("/objects/crossing", test_crossing_keeps_ids);
  g_test_add_func("/objects/smoothing", test_smoothing);
  g_test_add_func("/objects/calibrate-convergent",
                  test_calibrate_convergent_cameras);
  g_test_add_func("/objects/calibrate-two-points", test_calibrate_two_points);
  g_test_add_func("/objects/vertical-offset-estimate",
                  test_vertical_offset_estimate);
  g_test_add_func("/objects/vertical-offset-used", test_vertical_offset_used);
  g_test_add_func("/objects/far-disparity", test_far_disparity);
  return g_test_run();
}
