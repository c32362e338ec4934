// SPDX-License-Identifier: LGPL-2.1-or-later
//
// What the core tests compare a measured object with.

#pragma once

#include <glib.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "reldisp-core.h"
#include "reldisp-scene.h"

// Both views of a scene rendered into packed planes and analysed.
class RenderedPair {
 public:
  RenderedPair(int width, int height)
      : width_(width),
        height_(height),
        left_(static_cast<size_t>(width) * height),
        right_(static_cast<size_t>(width) * height) {}

  // The views at time t, analysed as the frame at timestamp_ns.
  void analyse(ReldispScene *scene, ReldispAnalyzer *analyzer, double t,
               int64_t timestamp_ns, ReldispResult &result) {
    g_assert_cmpint(
        reldisp_scene_render(scene, RELDISP_CAMERA_LEFT, t, width_, height_,
                             left_.data(), width_, nullptr, 0),
        ==, RELDISP_OK);
    g_assert_cmpint(
        reldisp_scene_render(scene, RELDISP_CAMERA_RIGHT, t, width_, height_,
                             right_.data(), width_, nullptr, 0),
        ==, RELDISP_OK);
    const ReldispPlane l{left_.data(), width_, height_, width_};
    const ReldispPlane r{right_.data(), width_, height_, width_};
    g_assert_cmpint(
        reldisp_analyzer_process(analyzer, &l, &r, timestamp_ns, &result), ==,
        RELDISP_OK);
  }

 private:
  int width_, height_;
  std::vector<uint8_t> left_, right_;
};

// The median of errors, the upper one of an even count (not empty).
inline double median_error(std::vector<double> errors) {
  g_assert_false(errors.empty());
  const auto middle = errors.begin() + errors.size() / 2;
  std::nth_element(errors.begin(), middle, errors.end());
  return *middle;
}

// The truth an object's disparity stands for: the mean of the truth of the
// pairs it used.
inline double truth_disparity(const ReldispObject &o,
                              const ReldispFigureTruth &f) {
  double sum = 0.0;
  int n = 0;
  if (o.leftmost_valid) {
    sum += f.leftmost_disparity;
    n++;
  }
  if (o.rightmost_valid) {
    sum += f.rightmost_disparity;
    n++;
  }
  return n ? sum / n : f.disparity;
}

// How many of the figure's columns the object's left-view box covers
// (negative: how far apart they are).
inline double columns_shared(const ReldispFigureTruth &f,
                             const ReldispObject &o) {
  return std::min(f.rightmost_x[RELDISP_CAMERA_LEFT], o.left.x1) -
         std::max(f.leftmost_x[RELDISP_CAMERA_LEFT], o.left.x0);
}

// Whether most of the object's left-view box is figure f's columns (not
// another figure's).
inline bool mostly_figure(const ReldispFigureTruth &f, const ReldispObject &o) {
  const double overlap = columns_shared(f, o);
  return overlap > 0.0 && overlap >= 0.6 * (o.left.x1 - o.left.x0);
}

// The object whose left-view box covers most of the figure's columns, or
// null.
inline const ReldispObject *object_of(const ReldispResult &r,
                                      const ReldispFigureTruth &f) {
  const ReldispObject *best = nullptr;
  double best_overlap = 0.0;
  for (uint32_t k = 0; k < r.n_objects; k++) {
    const ReldispObject &o = r.objects[k];
    if (!mostly_figure(f, o)) continue;
    const double overlap = columns_shared(f, o);
    if (overlap > best_overlap) {
      best_overlap = overlap;
      best = &o;
    }
  }
  return best;
}
