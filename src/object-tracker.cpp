// SPDX-License-Identifier: LGPL-2.1-or-later

#include "object-tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace reldisp {

namespace {

constexpr double kPi = 3.14159265358979323846;

// How much of two spans, each given by its centre and length, is shared
// (negative: how far apart they are).
double shared_span(double centre0, double length0, double centre1,
                   double length1) {
  return std::min(centre0 + length0 / 2, centre1 + length1 / 2) -
         std::max(centre0 - length0 / 2, centre1 - length1 / 2);
}

// Without timestamps the frames are taken to come at 30 per second.
constexpr double kDefaultFrameSeconds = 1.0 / 30.0;

// The One-Euro filter's speed estimate is itself smoothed at this cutoff.
constexpr double kSpeedCutoffHz = 1.0;

// A track and an object sharing this fraction of the narrower one's columns
// may be the same mover.
constexpr double kMinimumSharedColumns = 0.4;

// Per frame unseen (or of a box that changed size), a track's speeds shrink
// by this factor.
constexpr double kCoastingDamping = 0.7;
// A box is the same size within this fraction.
constexpr double kSameSizeFraction = 0.25;
// An object's disparity may differ from its track's prediction by this
// many px or this fraction.
constexpr double kDisparityGatePixels = 3.0;
constexpr double kDisparityGateFraction = 0.25;

constexpr double kDisparitySpeedGain = 0.2;

// A time offset estimate is used only when it is beyond both (s, and
// standard errors): below them the correction is within the noise.
constexpr double kMinimumAppliedOffset = 1e-3;
constexpr double kOffsetSignificance = 3.0;
// A skew correction less certain than this (px) refuses the pair.
constexpr double kMaximumSkewUncertainty = 1.0;
// The largest skew between two cameras of one frame rate: a frame (s).
constexpr double kPlausibleSkew = 1.0 / 30.0;
// An object's extremities are followed through this many frames unseen.
constexpr int kFollowedThroughMisses = 2;
// A skew below this (s) needs no known speed.
constexpr double kNegligibleSkew = 1e-3;
// The estimator's samples are those whose speed held within what a skew of
// this much (s) would turn into kMaximumSkewUncertainty: steady motion.
constexpr double kEstimatorSkewScale = 0.025;

// A track not seen for this long has left (or stopped moving).
constexpr double kTrackLifetimeSeconds = 2.5;

// A mover does not change depth by more than the disparity gate in a
// frame.  A valid object over most of the columns of a track seen this
// many frames running (and last frame), whose disparity the gate refuses,
// is a misread (an arm at the end of its swing moving in one view only,
// so each view's extremity is another part of the body) or a new mover in
// front: for this frame it is refused rather than reported.  Its new
// track carries on, so a real new mover is reported from the next frame.
constexpr uint32_t kSettledTrackAge = 5;
constexpr double kSameMoverColumns = 0.6;
// An object in doubt (the pictures did not bear it out) is held to this
// fraction instead: its track's history is what evidence there is.
constexpr double kDoubtfulGateFraction = 0.05;

// How far an unseen track's object may have gone, per second unseen, as a
// fraction of the frame width: a hidden mover comes out elsewhere.
constexpr double kCoastingReach = 0.25;

// The running vertical offset: the median of this many recent samples, known
// after kMinimumVerticalSamples.
constexpr size_t kVerticalWindow = 64;
constexpr uint32_t kMinimumVerticalSamples = 8;
// One mover's box is this tall in both views, to the thresholding of its
// top and bottom edges.
constexpr double kSameHeightPixels = 2.0;

// The far movers: a low percentile of the disparities of recent objects,
// known once enough have been seen.
constexpr size_t kFarWindow = 256;
constexpr uint32_t kFarMinimumSamples = 60;
constexpr double kFarPercentile = 0.05;

double smoothing_factor(double cutoff_hz, double dt) {
  const double tau = 1.0 / (2.0 * kPi * cutoff_hz);
  return 1.0 / (1.0 + tau / dt);
}

// How far (px) a track's disparity may move in a frame: a few px, or
// fraction of disparity.
double disparity_gate(double fraction, double disparity) {
  return std::max(kDisparityGatePixels, fraction * std::fabs(disparity));
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t half = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + half, v.end());
  if (v.size() % 2) return v[half];
  const double upper = v[half];
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + half));
}

}  // namespace

double OneEuroFilter::filter(double value, double dt, double time_constant,
                             double beta) {
  if (!initialised_ || !(dt > 0.0)) {
    initialised_ = true;
    value_ = value;
    speed_ = 0.0;
    return value_;
  }
  const double predicted = value_ + speed_ * dt;
  const double raw_speed = (value - value_) / dt;
  speed_ += smoothing_factor(kSpeedCutoffHz, dt) * (raw_speed - speed_);
  const double cutoff =
      1.0 / (2.0 * kPi * time_constant) + beta * std::fabs(speed_);
  value_ = predicted + smoothing_factor(cutoff, dt) * (value - predicted);
  return value_;
}

void ObjectTracker::reset() {
  // The alignment estimates describe the cameras, not the frames: kept.
  tracks_.clear();
  have_time_ = false;
}

void ObjectTracker::refresh_far_movers(const ReldispObject *objects,
                                       uint32_t n_objects,
                                       ReldispAlignment &alignment) {
  far_disparities_.resize(kFarWindow);
  for (uint32_t k = 0; k < n_objects; k++) {
    if (!objects[k].valid) continue;
    far_disparities_[far_next_] = objects[k].raw_disparity;
    far_next_ = (far_next_ + 1) % kFarWindow;
    far_samples_++;
  }
  const size_t held = std::min<size_t>(far_samples_, kFarWindow);
  alignment.far_samples = far_samples_;
  alignment.far_known = far_samples_ >= kFarMinimumSamples;
  if (!held) {
    alignment.far_disparity = 0.0;
    return;
  }
  std::vector<double> v(
      far_disparities_.begin(),
      far_disparities_.begin() + static_cast<ptrdiff_t>(held));
  const size_t at = static_cast<size_t>(kFarPercentile * (held - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<ptrdiff_t>(at), v.end());
  alignment.far_disparity = v[at];
}

bool ObjectTracker::mover_known_at(double x0, double x1, double d,
                                   double other_d, double &width) const {
  for (const Track &t : tracks_) {
    if (!t.has_disparity || t.disparity_in_doubt) continue;
    const double gate = disparity_gate(kDisparityGateFraction, t.disparity);
    if (std::fabs(t.disparity - d) > gate ||
        std::fabs(t.disparity - other_d) <= gate)
      continue;
    const double shared = shared_span(0.5 * (x0 + x1), x1 - x0, t.x, t.width);
    if (shared >= kMinimumSharedColumns * std::min(x1 - x0, t.width)) {
      width = t.width;
      return true;
    }
  }
  return false;
}

double ObjectTracker::time_offset(const ReldispParams &params) const {
  const TimeOffsetEstimator::Estimate e = time_offset_.estimate();
  // An estimate within its uncertainty of zero (or under a millisecond)
  // changes nothing that matters: synchronised cameras stay as they are.
  if (params.estimate_time_offset && e.known &&
      std::fabs(e.offset) > std::max(kMinimumAppliedOffset,
                                     kOffsetSignificance * e.standard_error))
    return e.offset;
  return params.time_offset_ns * 1e-9;
}

double ObjectTracker::follow_edges(EdgeMotion &e,
                                   const ReldispCameraMotion &box, double time,
                                   bool continuous, double skew) {
  const double dt = time - e.time;
  continuous = continuous && e.seen && dt > 0.0;
  const double width = box.x1 - box.x0;
  const bool same_size =
      e.seen && std::fabs(width - e.width) <=
                    kSameSizeFraction * std::max(width, e.width);
  double uncertain;  // px: how far a correction by this speed may be off
  if (continuous && e.has_speed) {
    const double now0 = (box.x0 - e.x0) / dt, now1 = (box.x1 - e.x1) / dt;
    // Where the box changed size (a limb started or stopped moving at one
    // side) the side whose speed held is the object's.
    const double now = same_size ? 0.5 * (now0 + now1)
                       : std::fabs(now0 - e.speed) <= std::fabs(now1 - e.speed)
                           ? now0
                           : now1;
    // Smoothed over two frames; the correction is trusted only while the
    // frame's own speed stays near it (not at a turn).
    e.previous_change = e.change;
    e.change = std::fabs(now - e.speed);
    e.speed = 0.5 * (e.speed + now);
    uncertain = std::max(e.change, 0.5 * e.previous_change) * std::fabs(skew);
    // Each side's speed over the last frame alone: moving an extremity by
    // it over a skew shorter than the frame interpolates between its last
    // two positions.  Where the box changed size one side jumped.
    const double now_sides[2] = {now0, now1};
    for (int k = 0; k < 2; k++) {
      e.side_change[k] =
          std::fabs(now_sides[k] - (e.has_side_speeds ? e.side_speed[k] : 0.0));
      e.side_speed[k] = now_sides[k];
    }
    e.has_side_speeds = same_size;
  } else if (continuous && same_size) {
    e.side_speed[0] = (box.x0 - e.x0) / dt;
    e.side_speed[1] = (box.x1 - e.x1) / dt;
    // A first speed: as uncertain as it is large.
    for (int k = 0; k < 2; k++) e.side_change[k] = std::fabs(e.side_speed[k]);
    e.has_side_speeds = true;
    e.speed = 0.5 * (e.side_speed[0] + e.side_speed[1]);
    e.change = e.previous_change = std::fabs(e.speed);
    e.has_speed = true;
    uncertain = e.change * std::fabs(skew);
  } else {
    // Not followed: its speed is not known at all.
    e.has_speed = false;
    e.has_side_speeds = false;
    e.change = e.previous_change = 0.0;
    uncertain = std::fabs(skew) > kNegligibleSkew
                    ? std::numeric_limits<double>::infinity()
                    : 0.0;
  }
  e.x0 = box.x0;
  e.x1 = box.x1;
  e.width = width;
  e.interval = continuous ? dt : 0.0;
  e.time = time;
  e.seen = true;
  return uncertain;
}

void ObjectTracker::correct_sides(const EdgeMotion &moved,
                                  const EdgeMotion &other,
                                  const double (&skews)[2], ReldispObject &o) {
  double *disparities[2] = {&o.leftmost_disparity, &o.rightmost_disparity};
  int *valid[2] = {&o.leftmost_valid, &o.rightmost_valid};
  for (int k = 0; k < 2; k++) {
    if (!*valid[k]) continue;
    const double v = moved.side_speed[k];
    // The union of a difference keeps, on each side, the frame whose
    // extremity reaches further out: the reference's where that side
    // moves inwards (the left side moving right), else the current one's.
    const bool from_reference = (k == 0) == (v >= 0.0);
    const double skew = skews[from_reference ? 1 : 0];
    // How far the correction may be off: a side accelerating by its
    // change over the interval bends its path by about this much between
    // the two positions interpolated; and the earlier view saw the same
    // side move at its own speed, a skew before (a turn between the two
    // views' instants shows only there).
    const double dt = moved.interval;
    double uncertain = std::numeric_limits<double>::infinity();
    if (dt > 0.0 && other.has_side_speeds)
      uncertain =
          std::max(moved.side_change[k] *
                       std::fabs(skew * (dt - std::fabs(skew))) / (2.0 * dt),
                   std::fabs(other.side_speed[k] - v) * std::fabs(skew));
    if (std::fabs(skew) > kNegligibleSkew &&
        uncertain > kMaximumSkewUncertainty) {
      *valid[k] = 0;
      continue;
    }
    // Exposed skew later, the side had moved on by v * skew, which reads
    // as that much less disparity.
    *disparities[k] += v * skew;
  }
}

void ObjectTracker::skews(const ReldispParams &params,
                          const ExposureTimes &times, double (&out)[2]) const {
  const double offset = time_offset(params);
  out[0] = times.current[1] - times.current[0] + offset;
  out[1] = times.reference[1] - times.reference[0] + offset;
}

// Every track moved on by its speed.
void ObjectTracker::predict(double dt) {
  for (Track &t : tracks_) {
    t.x += t.vx * dt;
    t.y += t.vy * dt;
    if (t.has_disparity) t.disparity += t.disparity_speed * dt;
    if (t.missed > 0) {
      // Unseen, a track slows down rather than flying off on a speed that
      // may have come from a piece of it starting or stopping.
      t.vx *= kCoastingDamping;
      t.vy *= kCoastingDamping;
      t.disparity_speed *= kCoastingDamping;
    }
  }
}

std::vector<int> ObjectTracker::associate(
    const ReldispParams &params, int width, const FrameTiming &ft,
    ReldispObject *objects, const bool *doubtful,
    const std::vector<Measure> &measures) {
  const uint32_t n_objects = static_cast<uint32_t>(measures.size());
  const double dt = ft.dt, skew = ft.skew;
  struct Candidate {
    double cost;
    size_t track;
    uint32_t object;
  };
  std::vector<Candidate> candidates;
  // Per object, a settled track over its columns whose disparity gate
  // refused it, or -1.
  std::vector<int> jumped_from(n_objects, -1);
  for (size_t i = 0; i < tracks_.size(); i++) {
    const Track &t = tracks_[i];
    for (uint32_t k = 0; k < n_objects; k++) {
      const Measure &m = measures[k];
      // Near enough, or sharing enough columns: one mover's box changes
      // size when its pieces start and stop moving.
      const double unseen = t.missed * dt;
      const double gate_x = std::max(24.0, 0.6 * std::max(m.w, t.width)) +
                            kCoastingReach * width * unseen;
      const double dx = std::fabs(m.x - t.x);
      const double shared = shared_span(m.x, m.w, t.x, t.width);
      const double shared_fraction =
          shared / std::max(1.0, std::min(m.w, t.width));
      if (dx > gate_x && shared_fraction < kMinimumSharedColumns) continue;
      // Nor on other rows: a tape crossing above a waving arm, sharing its
      // columns, is another mover.
      if (shared_span(m.y, m.h, t.y, t.height) <= 0.0) continue;
      // The best match shares most of both boxes, so that a sliver of a
      // mover does not take its id from the rest of it.
      double cost =
          1.0 - std::max(0.0, shared) / std::max(1.0, std::max(m.w, t.width));
      if (t.has_disparity) {
        // The track's disparity is brought to the left camera's instant;
        // the measurement is not yet.
        const EdgeMotion &e = t.edges[skew >= 0.0 ? 1 : 0];
        const double md = m.d + (e.has_speed ? e.speed : t.vx) * skew;
        // Free-running cameras whose offset is not known yet: a change of
        // speed (a turn) changes the disparity by the change times the
        // skew, up to a frame's worth, as much as the box moved against
        // the prediction.
        const double turn =
            std::fabs(m.x - t.x) * std::min(1.0, kPlausibleSkew / dt);
        const double gate_d =
            disparity_gate(kDisparityGateFraction,
                           std::max(std::fabs(md), std::fabs(t.disparity))) +
            turn;
        const double dd = std::fabs(md - t.disparity);
        // The doubtful's gate is within the plain one: an object in doubt
        // that jumped may still take the track (and keep its id).
        const double jump_gate =
            doubtful[k]
                ? disparity_gate(kDoubtfulGateFraction, t.disparity) + turn
                : gate_d;
        // A track whose disparity is in doubt is no depth to refuse by:
        // a walker's track that took the far figure's arm (5.5 px) at
        // 16.2 px, moved a fifth of the way as an outlier, refused the arm
        // in the next frame.  In the paper's mode the one object's depth
        // jumps between movers' extremities, and its track still refuses
        // as before.
        const bool settled =
            t.age >= kSettledTrackAge && t.missed == 0 &&
            (!t.disparity_in_doubt || !params.separate_objects);
        if (settled && objects[k].valid && dd > jump_gate &&
            shared >= kSameMoverColumns * std::max(m.w, t.width))
          jumped_from[k] = static_cast<int>(i);
        if (dd > gate_d) continue;
        cost += dd / gate_d;
      }
      cost += 0.5 * std::fabs(m.h - t.height) /
              std::max(1.0, std::max(m.h, t.height));
      // Between equals, the longer-lived track keeps its object.
      cost -= 0.1 * std::min(t.age, 30u) / 30.0;
      candidates.push_back({cost, i, k});
    }
  }
  std::sort(
      candidates.begin(), candidates.end(),
      [](const Candidate &a, const Candidate &b) { return a.cost < b.cost; });
  std::vector<int> track_of(n_objects, -1);
  std::vector<bool> track_taken(tracks_.size(), false);
  for (const Candidate &c : candidates) {
    if (track_taken[c.track] || track_of[c.object] >= 0) continue;
    track_taken[c.track] = true;
    track_of[c.object] = static_cast<int>(c.track);
  }
  // An object that jumped off the settled track it took, or that no other
  // object took, is refused, unless it took another track of its own
  // depth as long-lived: a near mover passing in front of a far one that
  // it hides is still the near one.  In the paper's mode the one object
  // is the whole picture's motion, whose tracks are no movers'.
  for (uint32_t k = 0; k < n_objects; k++) {
    const int from = jumped_from[k];
    if (from < 0 || (track_of[k] != from && track_taken[from])) continue;
    const int own = track_of[k];
    if (params.separate_objects && own >= 0 && own != from &&
        tracks_[own].age >= kSettledTrackAge)
      continue;
    refuse_pairs(params, width, objects[k]);
  }

  for (size_t i = 0; i < tracks_.size(); i++)
    if (!track_taken[i]) tracks_[i].missed++;
  for (uint32_t k = 0; k < n_objects; k++) {
    if (track_of[k] >= 0) continue;
    Track t{};
    t.id = next_id_++;
    if (next_id_ == 0) next_id_ = 1;
    t.x = measures[k].x;
    t.y = measures[k].y;
    t.width = measures[k].w;
    t.height = measures[k].h;
    track_of[k] = static_cast<int>(tracks_.size());
    tracks_.push_back(t);
  }
  return track_of;
}

void ObjectTracker::follow(const ReldispParams &params, int width,
                           const FrameTiming &ft, const Measure &m, Track &t,
                           ReldispObject &o) {
  const double dt = ft.dt, skew = ft.skew, largest_skew = ft.largest_skew;
  const double stamped_mean = ft.stamped_mean;
  const ExposureTimes &times = *ft.times;
  const double(&skews)[2] = ft.skews;
  // The time since this track was last seen: its speed spans it.
  const double seen_dt = dt * (t.missed + 1);
  const bool same_size =
      std::fabs(m.w - t.width) <= kSameSizeFraction * std::max(m.w, t.width);
  if (t.age > 0 && t.missed == 0 && same_size) {
    // The prediction moved t.x on by a frame of the old speed; the new
    // speed is what the measurement says about it.  A box that changed
    // size (a piece started or stopped moving) says nothing about it.
    const double x_before = t.x - t.vx * seen_dt;
    const double y_before = t.y - t.vy * seen_dt;
    t.vx = 0.5 * t.vx + 0.5 * (m.x - x_before) / seen_dt;
    t.vy = 0.5 * t.vy + 0.5 * (m.y - y_before) / seen_dt;
  } else if (!same_size) {
    t.vx *= kCoastingDamping;
    t.vy *= kCoastingDamping;
  }
  t.x = m.x;
  t.y = m.y;
  t.width = m.w;
  t.height = m.h;
  // Each view's extremities followed over the last frame; the pair is
  // brought to one instant by the speed of the view that exposed later,
  // moved back in time by the skew: its own recent motion (a turn it has
  // begun included), not a prediction from the other view.
  // Followed through a frame or two unseen (a frame where the cameras'
  // regions did not pair), over the time since.
  const bool continuous = t.age > 0 && t.missed <= kFollowedThroughMisses;
  double uncertainties[2];
  for (int c = 0; c < 2; c++)
    uncertainties[c] = follow_edges(t.edges[c], c == 0 ? o.left : o.right,
                                    times.current[c], continuous, largest_skew);
  const int later = skew >= 0.0 ? 1 : 0;
  const EdgeMotion &moved = t.edges[later];
  // Where the mean speed held, it tells the offset too (the estimator's
  // samples), from objects measured on both sides: a one-sided object's
  // disparity is one side's, and which side changes from frame to frame
  // (one mover of two side by side, a side refused), which no offset
  // explains.
  const bool steady = uncertainties[later] <= kMaximumSkewUncertainty;
  const EdgeMotion &left = t.edges[0];
  const bool both_sides = o.leftmost_valid && o.rightmost_valid;
  if (o.valid && both_sides && steady && moved.has_speed && left.has_speed &&
      std::max(left.change, left.previous_change) * kEstimatorSkewScale <
          kMaximumSkewUncertainty)
    time_offset_.add(t.id, times.current[RELDISP_CAMERA_LEFT], left.speed,
                     o.raw_disparity, stamped_mean);
  if (o.valid && moved.has_side_speeds &&
      (skews[0] != 0.0 || skews[1] != 0.0)) {
    correct_sides(moved, t.edges[1 - later], skews, o);
  } else if (o.valid && (!steady || !moved.has_speed) &&
             largest_skew > kNegligibleSkew) {
    // Where the correction is not known to a pixel (a turn, a track
    // just begun, a box that changed size), the pair is refused rather
    // than guessed.
    o.valid = o.leftmost_valid = o.rightmost_valid = 0;
  } else if (o.valid && moved.has_speed &&
             (skews[0] != 0.0 || skews[1] != 0.0)) {
    // A box that changed size: both sides by the mean speed, the
    // leading extremity from the current frames, the trailing one from
    // the references.
    const double v = moved.speed;
    o.leftmost_disparity += v * (v >= 0.0 ? skews[1] : skews[0]);
    o.rightmost_disparity += v * (v >= 0.0 ? skews[0] : skews[1]);
  }
  measure_pairs(params, width, o);
  if (o.valid) {
    if (t.has_disparity) {
      // An outlier (one extremity off for a frame) moves the track's
      // disparity a little and its speed not at all.
      const double innovation = o.raw_disparity - t.disparity;
      const double gate = disparity_gate(kDisparityGateFraction, t.disparity);
      const bool outlier = std::fabs(innovation) > 0.5 * gate;
      if (!outlier && t.missed == 0)
        t.disparity_speed += kDisparitySpeedGain * (innovation / seen_dt);
      t.disparity += (outlier ? 0.2 : 0.6) * innovation;
      t.disparity_in_doubt = std::fabs(innovation) > gate;
    } else {
      t.disparity = o.raw_disparity;
      t.disparity_in_doubt = false;
    }
    t.has_disparity = true;
    if (params.smoothing > 0.0) {
      o.disparity = t.smoother.filter(o.raw_disparity, seen_dt,
                                      params.smoothing, params.smoothing_beta);
      o.smoothed = 1;
      reldisp_distance_from_disparity(&params, width, o.disparity,
                                      &o.relative_distance, &o.distance);
    }
  }
  t.missed = 0;
  t.age++;
  o.id = t.id;
  o.age = t.age;
}

void ObjectTracker::EdgeOffsets::add(double offset) {
  ring.resize(kVerticalWindow);
  ring[next] = offset;
  next = (next + 1) % kVerticalWindow;
  samples++;
}

bool ObjectTracker::EdgeOffsets::known() const {
  return samples >= kMinimumVerticalSamples;
}

double ObjectTracker::EdgeOffsets::median() const {
  const size_t held = std::min<size_t>(samples, kVerticalWindow);
  return median_of(std::vector<double>(
      ring.begin(), ring.begin() + static_cast<ptrdiff_t>(held)));
}

void ObjectTracker::forget_pixel_estimates() {
  whole_edges_ = EdgeOffsets();
  cut_edges_ = EdgeOffsets();
  far_next_ = 0;
  far_samples_ = 0;
}

const ObjectTracker::EdgeOffsets &ObjectTracker::vertical_edges() const {
  return whole_edges_.known() || !cut_edges_.known() ? whole_edges_
                                                     : cut_edges_;
}

bool ObjectTracker::vertical_offset_estimate(double &offset) const {
  const EdgeOffsets &edges = vertical_edges();
  offset = edges.median();
  return edges.known();
}

void ObjectTracker::refresh_alignment(const ReldispParams &params,
                                      const ReldispObject *objects,
                                      uint32_t n_objects,
                                      ReldispAlignment &alignment) {
  // The vertical offset from the edges of every paired object, valid or
  // not (an offset beyond vertical_tolerance makes every object invalid,
  // and that is when the estimate is needed), whose boxes are as tall in
  // both views: one mover seen twice.  Regions merged differently in the
  // two views (a row of people in one, part of it in the other) are paired
  // too, and their tops and bottoms are different movers'; a mover found
  // in a left region that nothing on the right matched has the left box
  // for its right one, an offset of 0.  On the plaza footage with the
  // views 2 px apart, with those the estimate was more than 0.5 px off in
  // 387-624 of 792 frames, mostly near 0.  An object cut by the same
  // border in both views (a person before a webcam, cut by the bottom)
  // has one edge to tell, and no height to check the pairing by: such
  // edges are used only while the others are too few, and only within
  // vertical_tolerance of vertical_offset (on the plaza, boxes as high as
  // the picture in both views, one region holding different movers in
  // each, read -37 to -60 px, and 7 frames were matched 37 px off).
  for (uint32_t k = 0; k < n_objects; k++) {
    const ReldispObject &o = objects[k];
    if (o.left.brightness_change || o.right.brightness_change) continue;
    if (o.right_region < 0) continue;
    const ReldispCameraMotion &l = o.left, &r = o.right;
    const bool tops = !l.top_at_border && !r.top_at_border;
    const bool bottoms = !l.bottom_at_border && !r.bottom_at_border;
    if (tops && bottoms) {
      if (std::fabs((l.y1 - l.y0) - (r.y1 - r.y0)) > kSameHeightPixels)
        continue;
      whole_edges_.add(l.y0 - r.y0);
      whole_edges_.add(l.y1 - r.y1);
      continue;
    }
    double edge;
    if (tops && l.bottom_at_border && r.bottom_at_border)
      edge = l.y0 - r.y0;
    else if (bottoms && l.top_at_border && r.top_at_border)
      edge = l.y1 - r.y1;
    else
      continue;
    if (std::fabs(edge - params.vertical_offset) <= params.vertical_tolerance)
      cut_edges_.add(edge);
  }
  alignment.vertical_offset_samples = vertical_edges().samples;
  alignment.vertical_offset_known =
      vertical_offset_estimate(alignment.vertical_offset);
  refresh_far_movers(objects, n_objects, alignment);
  time_offset_.refit();
  const TimeOffsetEstimator::Estimate e = time_offset_.estimate();
  alignment.time_offset_known = e.known;
  alignment.time_offset_estimate_ns = std::llround(e.offset * 1e9);
  alignment.time_offset_samples = e.samples;
}

int64_t ObjectTracker::update(const ReldispParams &params, int width,
                              int64_t timestamp, const ExposureTimes &times,
                              ReldispObject *objects, const bool *doubtful,
                              uint32_t n_objects, ReldispAlignment &alignment) {
  FrameTiming ft;
  ft.times = &times;
  this->skews(params, times, ft.skews);
  // By the timestamps alone, and as used.
  ft.stamped_mean = 0.5 * ((times.current[1] - times.current[0]) +
                           (times.reference[1] - times.reference[0]));
  ft.skew = 0.5 * (ft.skews[0] + ft.skews[1]);
  ft.largest_skew = std::max(std::fabs(ft.skews[0]), std::fabs(ft.skews[1]));
  ft.dt = kDefaultFrameSeconds;
  if (timestamp >= 0 && have_time_ && timestamp > last_time_)
    ft.dt = (timestamp - last_time_) * 1e-9;
  have_time_ = timestamp >= 0;
  last_time_ = timestamp;

  last_dt_ = ft.dt;
  clock_ += ft.dt;
  predict(ft.dt);
  // Where each object is.
  std::vector<Measure> measures(n_objects);
  for (uint32_t k = 0; k < n_objects; k++) {
    const ReldispObject &o = objects[k];
    Measure &m = measures[k];
    m.x = 0.5 * (o.left.x0 + o.left.x1);
    m.y = 0.5 * (o.left.y0 + o.left.y1);
    m.w = o.left.x1 - o.left.x0;
    m.h = o.left.y1 - o.left.y0;
    m.d = o.valid ? o.raw_disparity
                  : 0.5 * ((o.left.x0 + o.left.x1) - (o.right.x0 + o.right.x1));
  }
  const std::vector<int> track_of =
      associate(params, width, ft, objects, doubtful, measures);
  for (uint32_t k = 0; k < n_objects; k++)
    follow(params, width, ft, measures[k], tracks_[track_of[k]], objects[k]);

  // Tracks gone for too long leave.
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [dt = ft.dt](const Track &t) {
                                 return t.missed * dt > kTrackLifetimeSeconds;
                               }),
                tracks_.end());

  refresh_alignment(params, objects, n_objects, alignment);
  return std::llround(ft.skews[0] * 1e9);
}

}  // namespace reldisp
