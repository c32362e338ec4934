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

#include "filled-frames.hpp"
#include "objects.hpp"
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
// the nearer one's pair, its box over both.  A is half B's height, so the
// motion is not divided before (two movers alike in height are:
// core/division/side-by-side-divided).
void test_side_by_side_across_a_gap() {
  // B at disparity 6 on the left, A at 8 on the right; each box ends at
  // its side of the gap [150, 160) in the left view, give or take a
  // reduced column.
  assert_cut_in_two(analyse_side_by_side(80, 150, 6, 160, 220, 8, 100),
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
  g_test_add_func("/objects/two-figures", test_two_figures);
  g_test_add_func("/objects/crossing", test_crossing_keeps_ids);
  g_test_add_func("/objects/smoothing", test_smoothing);
  g_test_add_func("/objects/calibrate-convergent",
                  test_calibrate_convergent_cameras);
  g_test_add_func("/objects/calibrate-two-points", test_calibrate_two_points);
  g_test_add_func("/objects/vertical-offset-estimate",
                  test_vertical_offset_estimate);
  g_test_add_func("/objects/vertical-offset-used", test_vertical_offset_used);
  g_test_add_func("/objects/unmatched-region", test_unmatched_region);
  g_test_add_func("/objects/far-disparity", test_far_disparity);
  g_test_add_func("/objects/stacked-movers-apart", test_stacked_movers_apart);
  g_test_add_func("/objects/side-by-side-divided", test_side_by_side_divided);
  g_test_add_func("/objects/side-by-side-across-a-gap",
                  test_side_by_side_across_a_gap);
  g_test_add_func("/objects/side-by-side-at-one-depth-apart",
                  test_side_by_side_at_one_depth_apart);
  g_test_add_func("/objects/side-by-side-at-two-depths",
                  test_side_by_side_at_two_depths);
  g_test_add_func("/objects/near-edge-alone-paired",
                  test_near_edge_alone_paired);
  g_test_add_func("/objects/one-pair-trimmed-to-its-depth",
                  test_one_pair_trimmed_to_its_depth);
  g_test_add_func("/objects/misplaced-together-refused",
                  test_misplaced_together_refused);
  g_test_add_func("/objects/agreeing-pair-placed-further-dropped",
                  test_agreeing_pair_placed_further_dropped);
  g_test_add_func("/objects/sliver-not-paired", test_sliver_not_paired);
  g_test_add_func("/objects/cut-region-not-a-size", test_cut_region_not_a_size);
  g_test_add_func("/objects/rows-offset-of-boxes", test_rows_offset_of_boxes);
  g_test_add_func("/objects/pairs-agree-within-a-pixel",
                  test_pairs_agree_within_a_pixel);
  g_test_add_func("/objects/ambiguous-partner-refused",
                  test_ambiguous_partner_refused);
  return g_test_run();
}
