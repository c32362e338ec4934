// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Objects held through the frames they are not measured in: an arm at the
// turn of its wave, where the two frames differenced show it in one place,
// a mover that stopped, pairs refused for a frame.

#include <algorithm>
#include <cmath>
#include <vector>

#include "object-tracker.hpp"

namespace reldisp {

namespace {

// A held mover stayed in place: its objects' box centres over the last
// kRestSeconds it was seen lie within this many px, or this fraction of
// its width; there are at least kRestSightings of them, spanning at
// least kRestSpanSeconds (a walker's objects a frame apart lie close),
// in at least kRestDensity of its frames (a track that took a walker's
// back and, 0.4 s later, its front saw them in one place).
constexpr double kRestSeconds = 0.5;
constexpr uint32_t kRestSightings = 3;
constexpr double kRestSpanSeconds = 0.25;
constexpr double kRestDensity = 0.5;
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

void ObjectTracker::record_sighting(Track &t, const ReldispObject &o) const {
  const int next = static_cast<int>(t.sightings % kRestSamples);
  t.seen_x[next] = 0.5 * (o.left.x0 + o.left.x1);
  t.seen_at[next] = clock_;
  t.sightings++;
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
  const uint32_t recorded = std::min<uint32_t>(t.sightings, kRestSamples);
  const int last = static_cast<int>((t.sightings - 1) % kRestSamples);
  double lowest = t.seen_x[last], highest = lowest;
  uint32_t recent = 0;
  double span = 0.0;
  for (uint32_t k = 0; k < recorded; k++) {
    const double before = t.seen_at[last] - t.seen_at[k];
    if (before > kRestSeconds) continue;
    lowest = std::min(lowest, t.seen_x[k]);
    highest = std::max(highest, t.seen_x[k]);
    span = std::max(span, before);
    recent++;
  }
  const double frames = span / std::max(last_dt_, 1e-3) + 1.0;
  if (recent < kRestSightings || span < kRestSpanSeconds ||
      recent < kRestDensity * frames || highest - lowest > drift)
    return false;
  if (std::fabs(t.disparity_speed) * since > kHeldDepthPixels) return false;
  if (box.x1 - box.x0 > (1.0 + kHeldWidening) * width + drift) return false;
  const double area = (box.x1 - box.x0) * (box.y1 - box.y0);
  for (uint32_t k = 0; k < n; k++) {
    const ReldispObject &o = objects[k];
    if (!o.valid) continue;
    const double shared = area_shared(o.left, box);
    // Over part of it at its depth: the same mover, measured under
    // another track.
    if (shared > kCoveredFraction * area ||
        (shared > 0.0 &&
         std::fabs(o.raw_disparity - t.measured.raw_disparity) <=
             kHeldDepthPixels))
      return false;
  }
  return true;
}

uint32_t ObjectTracker::hold(const ReldispParams &params, int frame_width,
                             ReldispObject *objects, uint32_t n,
                             uint32_t capacity) {
  const uint32_t found = n;
  // The tracks that may be held, each with its object of this frame (an
  // invalid one) or none.
  struct Candidate {
    Track *track;
    ReldispObject *own;
  };
  std::vector<Candidate> candidates;
  for (Track &t : tracks_) {
    ReldispObject *own = nullptr;
    for (uint32_t k = 0; k < found; k++)
      if (objects[k].id == t.id) own = &objects[k];
    if (own) record_sighting(t, *own);
    if (own && own->valid) {
      t.measured = *own;
      t.has_measured = true;
      t.unmeasured_seconds = 0.0;
      t.unmeasured_frames = 0;
      continue;
    }
    if (!t.has_measured) continue;
    t.unmeasured_seconds += last_dt_;
    t.unmeasured_frames++;
    candidates.push_back({&t, own});
  }
  // The latest measurement first: a mover measured again under another
  // track (its pieces moving differently) is held once, by the newest.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate &a, const Candidate &b) {
                     return a.track->unmeasured_seconds <
                            b.track->unmeasured_seconds;
                   });
  std::vector<ReldispCameraMotion> held_boxes;
  for (const Candidate &c : candidates) {
    const Track &t = *c.track;
    const ReldispCameraMotion &box = c.own ? c.own->left : t.measured.left;
    if ((!c.own && n >= capacity) ||
        !still_holds(params, frame_width, t, box, objects, found))
      continue;
    if (std::any_of(held_boxes.begin(), held_boxes.end(),
                    [&box](const ReldispCameraMotion &b) {
                      return area_shared(b, box) > 0.0;
                    }))
      continue;
    held_boxes.push_back(box);
    if (c.own) {
      carry_depth(t.measured, t.unmeasured_frames, *c.own);
      continue;
    }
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
