// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Objects held through the frames they are not measured in: an arm at the
// turn of its wave, where the two frames differenced show it in one place,
// a mover that stopped, pairs refused for a frame.

#include <algorithm>
#include <cmath>

#include "object-tracker.hpp"

namespace reldisp {

namespace {

// A held mover was at rest: its measured box centres over the last
// kRestSeconds (at least kRestMeasurements of them) within this many px,
// or this fraction of its width.
constexpr double kRestSeconds = 0.5;
constexpr uint32_t kRestMeasurements = 3;
constexpr double kHeldDriftPixels = 16.0;
constexpr double kHeldDriftFraction = 0.5;
// Nor its depth by more than this (px), by the speed of its disparity.
constexpr double kHeldDepthPixels = 1.0;
// Where a valid object covers more than this fraction of the box, what
// moves there is that object; a box grown by more than this fraction of
// the measured one (and the drift) holds another mover too.
constexpr double kCoveredFraction = 0.5;
constexpr double kHeldWidening = 0.5;
// Only a mover followed for this many frames is known to have stayed in
// place; a new track may be a piece of a walker.
constexpr uint32_t kHeldTrackAge = 5;

double area_shared(const ReldispCameraMotion &a, const ReldispCameraMotion &b) {
  const double w = std::min(a.x1, b.x1) - std::max(a.x0, b.x0);
  const double h = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
  return w > 0.0 && h > 0.0 ? w * h : 0.0;
}

// The measurement's depth carried to o, held for `frames` frames.
void carry_depth(const ReldispObject &measured, uint32_t frames,
                 ReldispObject &o) {
  o.disparity = measured.disparity;
  o.smoothed = measured.smoothed;
  o.relative_distance = measured.relative_distance;
  o.has_distance = measured.has_distance;
  o.distance = measured.distance;
  o.held = frames;
}

}  // namespace

void ObjectTracker::record_measurement(Track &t, const ReldispObject &o) const {
  t.measured = o;
  const int next = static_cast<int>(t.measurements % kRestSamples);
  t.measured_x[next] = 0.5 * (o.left.x0 + o.left.x1);
  t.measured_at[next] = clock_;
  t.measurements++;
}

bool ObjectTracker::still_holds(const ReldispParams &params, int frame_width,
                                const Track &t, const ReldispCameraMotion &box,
                                const ReldispObject *objects,
                                uint32_t n) const {
  const double since = t.unmeasured_seconds;
  if (!t.has_measured || since > params.hold_time || t.age < kHeldTrackAge)
    return false;
  const ReldispCameraMotion &l = t.measured.left, &r = t.measured.right;
  const double width = l.x1 - l.x0;
  const double drift = std::max(kHeldDriftPixels, kHeldDriftFraction * width);
  // Near a side of the picture it may be leaving, a piece of it measured
  // while the rest was already beyond the side.
  const double reach = width + drift;
  if (std::min(l.x0, r.x0) < reach ||
      std::max(l.x1, r.x1) > frame_width - reach)
    return false;
  const uint32_t recorded = std::min<uint32_t>(t.measurements, kRestSamples);
  const int last = static_cast<int>((t.measurements - 1) % kRestSamples);
  double lowest = t.measured_x[last], highest = lowest;
  uint32_t recent = 0;
  for (uint32_t k = 0; k < recorded; k++) {
    if (t.measured_at[last] - t.measured_at[k] > kRestSeconds) continue;
    lowest = std::min(lowest, t.measured_x[k]);
    highest = std::max(highest, t.measured_x[k]);
    recent++;
  }
  if (recent < kRestMeasurements || highest - lowest > drift) return false;
  if (std::fabs(t.disparity_speed) * since > kHeldDepthPixels) return false;
  if (box.x1 - box.x0 > (1.0 + kHeldWidening) * width + drift) return false;
  const double area = (box.x1 - box.x0) * (box.y1 - box.y0);
  for (uint32_t k = 0; k < n; k++)
    if (objects[k].valid &&
        area_shared(objects[k].left, box) > kCoveredFraction * area)
      return false;
  return true;
}

uint32_t ObjectTracker::hold(const ReldispParams &params, int frame_width,
                             ReldispObject *objects, uint32_t n,
                             uint32_t capacity) {
  const uint32_t found = n;
  for (Track &t : tracks_) {
    ReldispObject *own = nullptr;
    for (uint32_t k = 0; k < found; k++)
      if (objects[k].id == t.id) own = &objects[k];
    if (own && own->valid) {
      record_measurement(t, *own);
      t.has_measured = true;
      t.unmeasured_seconds = 0.0;
      t.unmeasured_frames = 0;
      continue;
    }
    if (!t.has_measured) continue;
    t.unmeasured_seconds += last_dt_;
    t.unmeasured_frames++;
    if (own) {
      if (still_holds(params, frame_width, t, own->left, objects, found))
        carry_depth(t.measured, t.unmeasured_frames, *own);
      continue;
    }
    if (n >= capacity ||
        !still_holds(params, frame_width, t, t.measured.left, objects, found))
      continue;
    // Unseen: where it was measured.
    ReldispObject &o = objects[n++];
    o = t.measured;
    o.valid = o.leftmost_valid = o.rightmost_valid = 0;
    o.raw_disparity = o.leftmost_disparity = o.rightmost_disparity = 0.0;
    o.confidence = 0.0;
    o.left_region = o.right_region = -1;
    o.left.moving_pixels = o.right.moving_pixels = 0;
    o.age = t.age;
    carry_depth(t.measured, t.unmeasured_frames, o);
  }
  return n;
}

}  // namespace reldisp
