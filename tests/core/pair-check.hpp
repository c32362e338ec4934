// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Every extremity pair of a run checked against what the scene shows at
// its column, and each figure in view checked for an object standing for
// it.

#pragma once

#include <glib.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "reldisp-core.h"
#include "reldisp-scene.h"
#include "scene-truth.hpp"

namespace pair_check {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kFps = 30.0;

// A figure moves up to this far between a frame and its reference, and
// an extremity may come from either: columns this far off a figure's
// span still belong to it.
constexpr double kColumnMargin = 12.0;

// The least |d - truth| over what moves at left-view columns [x0, x1]:
// the figures whose span meets them (their centre and extremity
// disparities; the shadow's depth is in the extremities) and the tape.
// Infinite when nothing is there: an object that is not there.
inline double error_over(const ReldispSceneTruth &t, double x0, double x1,
                         double d) {
  double best = INFINITY;
  for (int k = 0; k < t.n_figures; k++) {
    const ReldispFigureTruth &f = t.figures[k];
    if (x1 < f.leftmost_x[RELDISP_CAMERA_LEFT] - kColumnMargin ||
        x0 > f.rightmost_x[RELDISP_CAMERA_LEFT] + kColumnMargin)
      continue;
    for (double truth :
         {f.disparity, f.leftmost_disparity, f.rightmost_disparity})
      best = std::min(best, std::fabs(d - truth));
  }
  if (t.band_disparity > 0.0)
    best = std::min(best, std::fabs(d - t.band_disparity));
  return best;
}

// A pair at column x may come from the frame or from its reference: it is
// as right as it is for either instant.
inline double pair_error(const ReldispSceneTruth *t, double x, double d) {
  return std::min(error_over(t[0], x, x, d), error_over(t[1], x, x, d));
}

// An object whose left-view box is [x0, x1], at either instant.  An object
// between two figures' disparities (the mean of one figure's pair and
// another's) is near neither.
inline double object_error(const ReldispSceneTruth *t, double x0, double x1,
                           double d) {
  return std::min(error_over(t[0], x0, x1, d), error_over(t[1], x0, x1, d));
}

struct Tally {
  int frames = 0;
  int pairs = 0;
  int off_1px = 0;
  int off_5px = 0;
  // Per figure: frames it was wholly in both views and not occluded, and
  // of those the frames a valid object measured it (measuring_object).
  int visible[RELDISP_SCENE_MAX_FIGURES] = {};
  int measured[RELDISP_SCENE_MAX_FIGURES] = {};
  // Of the other frames, why it was not: its own object had no valid
  // pair, or read another depth than the figure's (more than 1 px off:
  // another mover's pair in its box); an object over more than half its
  // columns was mostly other things (a wider region); objects covered less
  // of it; none reached it.
  enum Unmeasured {
    kOwnInvalid,
    kOwnOtherDepth,
    kWithinWider,
    kPartly,
    kInNone,
    kWhyCount
  };
  int unmeasured[RELDISP_SCENE_MAX_FIGURES][kWhyCount] = {};
  // Of the frames in view, those in which neither of the figure's
  // extremities moved kStillPixels since the reference (a figure at rest
  // whose waving arm turns: its motion has no extremities to pair), and
  // of them the frames it was measured in all the same.
  int still[RELDISP_SCENE_MAX_FIGURES] = {};
  int measured_still[RELDISP_SCENE_MAX_FIGURES] = {};
  // Of the frames it was not measured in, those in which a held object
  // (ReldispObject.held) over its columns read its depth.
  int held[RELDISP_SCENE_MAX_FIGURES] = {};
  // Held objects, and those whose disparity is this far from every
  // figure in their columns: a depth held past its mover.
  int held_objects = 0;
  int held_off_1px = 0;
  int held_off_5px = 0;
  // Pairs of held objects of one frame whose left-view boxes overlap: one
  // mover held twice.
  int held_overlaps = 0;
  int valid_objects = 0;
  // Valid objects whose disparity (this frame's, not smoothed) is this far
  // from every figure in their columns.
  int objects_off_1px = 0;
  int objects_off_5px = 0;
  // The least confidence of a valid object.
  double least_confidence = 1.0;
  // Valid objects by confidence, in bins up to each bound and the last one
  // above them; of each bin, those with a pair off by more than 1 px and by
  // more than 5 px.
  static constexpr double kConfidenceBounds[] = {0.2, 0.3, 0.5};
  static constexpr int kConfidenceBins = 4;
  int by_confidence[kConfidenceBins] = {};
  int by_confidence_off_1px[kConfidenceBins] = {};
  int by_confidence_off_5px[kConfidenceBins] = {};
  double objects_per_frame() const {
    return frames ? static_cast<double>(valid_objects) / frames : 0.0;
  }

  void count(double error) {
    pairs++;
    off_1px += error > 1.0;
    off_5px += error > 5.0;
  }

  // A valid object of this confidence whose worse pair is this far off.
  void count_confidence(double confidence, double worst_pair_error) {
    int bin = 0;
    while (bin < kConfidenceBins - 1 && confidence >= kConfidenceBounds[bin])
      bin++;
    by_confidence[bin]++;
    by_confidence_off_1px[bin] += worst_pair_error > 1.0;
    by_confidence_off_5px[bin] += worst_pair_error > 5.0;
  }
};

// Less than this (px) between a frame and its reference, an extremity
// has not moved: the motion's edge lies where the filtered difference
// crosses the threshold, and a sub-pixel step of an edge seldom takes it
// across.
constexpr double kStillPixels = 1.0;

// Whether neither of figure f's extremities, in the left view, moved
// kStillPixels from the reference's truth (which lists the same figures).
inline bool extremities_still(const ReldispFigureTruth &f,
                              const ReldispSceneTruth &reference) {
  for (int k = 0; k < reference.n_figures; k++) {
    const ReldispFigureTruth &r = reference.figures[k];
    if (r.id != f.id) continue;
    const int left = RELDISP_CAMERA_LEFT;
    return std::fabs(f.leftmost_x[left] - r.leftmost_x[left]) < kStillPixels &&
           std::fabs(f.rightmost_x[left] - r.rightmost_x[left]) < kStillPixels;
  }
  return false;
}

// Whether a valid object over figure f's columns reads its depth: within
// 1 px of the figure's disparities at the pairs it used.
inline bool stands_for(const ReldispObject &o, const ReldispFigureTruth &f) {
  return std::fabs(o.raw_disparity - truth_disparity(o, f)) <= 1.0;
}

// The valid object that measures figure f: its own object (object_of)
// where that reads its depth, else another valid object over its columns
// (most of it the figure's) that does: a mover found inside a region at
// its own depth, where the region's object, which covers more of the
// figure, holds the figures behind it too.  Null when none does.
inline const ReldispObject *measuring_object(const ReldispResult &r,
                                             const ReldispFigureTruth &f) {
  const ReldispObject *own = object_of(r, f);
  if (own && own->valid && stands_for(*own, f)) return own;
  for (uint32_t k = 0; k < r.n_objects; k++) {
    const ReldispObject &o = r.objects[k];
    if (o.valid && mostly_figure(f, o) && stands_for(o, f)) return &o;
  }
  return nullptr;
}

// Whether a held object over most of figure f's columns reads its depth.
inline bool held_at_depth(const ReldispResult &r, const ReldispFigureTruth &f) {
  for (uint32_t k = 0; k < r.n_objects; k++) {
    const ReldispObject &o = r.objects[k];
    if (o.held && mostly_figure(f, o) &&
        std::fabs(o.disparity - f.disparity) <= 1.0)
      return true;
  }
  return false;
}

// Why figure f, whose own object (object_of) is o or none, was not
// measured.
inline Tally::Unmeasured unmeasured_why(const ReldispResult &r,
                                        const ReldispFigureTruth &f,
                                        const ReldispObject *o) {
  if (o) return o->valid ? Tally::kOwnOtherDepth : Tally::kOwnInvalid;
  double most = 0.0;
  for (uint32_t k = 0; k < r.n_objects; k++)
    most = std::max(most, columns_shared(f, r.objects[k]));
  const double width =
      f.rightmost_x[RELDISP_CAMERA_LEFT] - f.leftmost_x[RELDISP_CAMERA_LEFT];
  if (most > 0.5 * width) return Tally::kWithinWider;
  return most > 0.0 ? Tally::kPartly : Tally::kInNone;
}

inline void tally_frame(const ReldispResult &r, const ReldispSceneTruth *truths,
                        Tally &tally) {
  const ReldispSceneTruth &t = truths[0];
  tally.frames++;
  for (uint32_t k = 0; k < r.n_objects; k++) {
    const ReldispObject &o = r.objects[k];
    if (o.held) {
      const double e = object_error(truths, o.left.x0, o.left.x1, o.disparity);
      tally.held_objects++;
      tally.held_off_1px += e > 1.0;
      tally.held_off_5px += e > 5.0;
      for (uint32_t j = 0; j < k; j++) {
        const ReldispCameraMotion &a = o.left, &b = r.objects[j].left;
        tally.held_overlaps += r.objects[j].held &&
                               std::min(a.x1, b.x1) > std::max(a.x0, b.x0) &&
                               std::min(a.y1, b.y1) > std::max(a.y0, b.y0);
      }
    }
    if (!o.valid) continue;
    tally.valid_objects++;
    tally.least_confidence = std::min(tally.least_confidence, o.confidence);
    const double e =
        object_error(truths, o.left.x0, o.left.x1, o.raw_disparity);
    tally.objects_off_1px += e > 1.0;
    tally.objects_off_5px += e > 5.0;
    double worst = 0.0;
    if (o.leftmost_valid) {
      const double pe = pair_error(truths, o.left.x0, o.leftmost_disparity);
      tally.count(pe);
      worst = std::max(worst, pe);
    }
    if (o.rightmost_valid) {
      const double pe = pair_error(truths, o.left.x1, o.rightmost_disparity);
      tally.count(pe);
      worst = std::max(worst, pe);
    }
    tally.count_confidence(o.confidence, worst);
  }
  for (int k = 0; k < t.n_figures; k++) {
    const ReldispFigureTruth &f = t.figures[k];
    if (!f.within_both_views || f.occluded) continue;
    tally.visible[k]++;
    const bool still = extremities_still(f, truths[1]);
    tally.still[k] += still;
    if (measuring_object(r, f)) {
      tally.measured[k]++;
      tally.measured_still[k] += still;
      continue;
    }
    tally.held[k] += held_at_depth(r, f);
    tally.unmeasured[k][unmeasured_why(r, f, object_of(r, f))]++;
  }
}

// The sensor noise the tallies are played at (sigma, grey levels), unless
// said: half the test source's default.
constexpr double kPlayedNoise = 1.0;

// The analyzer takes params, or its defaults when null; the right view
// lies vertical_shift px lower.
inline Tally play(ReldispScenario scenario, double seconds,
                  double noise = kPlayedNoise,
                  const ReldispParams *params = nullptr,
                  double vertical_shift = 0.0) {
  ReldispSceneParams sp;
  reldisp_scene_params_init_defaults(&sp);
  sp.scenario = scenario;
  sp.noise = noise;
  sp.vertical_shift = vertical_shift;
  ReldispScene *scene = reldisp_scene_new(&sp, nullptr);
  g_assert_nonnull(scene);
  ReldispAnalyzer *analyzer = reldisp_analyzer_new(params, nullptr);
  g_assert_nonnull(analyzer);
  RenderedPair views(kWidth, kHeight);
  Tally tally;
  ReldispSceneTruth truths[2] = {};
  const int n = static_cast<int>(seconds * kFps);
  for (int i = 0; i < n; i++) {
    const double t = i / kFps;
    ReldispResult result;
    views.analyse(scene, analyzer, t, static_cast<int64_t>(t * 1e9 + 0.5),
                  result);
    // This frame's truth and its reference's.
    truths[1] = truths[0];
    g_assert_cmpint(reldisp_scene_truth(scene, t, kWidth, kHeight, &truths[0]),
                    ==, RELDISP_OK);
    if (result.state == RELDISP_FRAME_ANALYSED)
      tally_frame(result, truths, tally);
  }
  reldisp_analyzer_free(analyzer);
  reldisp_scene_free(scene);
  return tally;
}

}  // namespace pair_check
