// SPDX-License-Identifier: LGPL-2.1-or-later
//
// From the two cameras' moving regions to objects: conjugate regions matched
// under the constraints of parallel cameras, ids kept across frames, the
// disparity smoothed per object, and running estimates of the cameras'
// alignment.

#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "patch-agreement.hpp"
#include "reldisp-core.h"
#include "time-offset.hpp"

namespace reldisp {

// The One-Euro filter (Casiez, Roussel and Vogel, CHI 2012): a low-pass
// filter whose cutoff rises with the speed of the signal, so that it is
// steady at rest and follows quickly when the value moves.  This variant
// predicts with the filtered speed before blending, which removes the
// first-order filter's lag on a steady trend.
class OneEuroFilter {
 public:
  void reset() { initialised_ = false; }
  double filter(double value, double dt, double time_constant, double beta);

 private:
  bool initialised_ = false;
  double value_ = 0.0;
  double speed_ = 0.0;
};

// Two disparities too far apart for one mover: further apart than an
// object's two pairs may be (kPairsAgreePixels, kPairsAgreeFraction of the
// larger).
bool too_far_apart(double a, double b);

// max_disparity, or half the width where it is 0.
double largest_disparity(const ReldispParams &params, int width);

// An object's disparity from its valid extremity pairs (their mean; valid
// when there is one), and the distances of it.
void measure_pairs(const ReldispParams &params, int width, ReldispObject &o);

// Checks o's valid extremity pairs against each other and, with views
// (may be null: nothing refused), against the pictures at each extremity;
// refuses a pair the pictures refute where the pairs disagree, measures
// the pairs again, and returns how well the pairs are borne out, 0..1.
double confirm_extremity_pairs(const ReldispParams &params, int width,
                               const StereoViews *views, ReldispObject &o);

// o's confidence once its pairs are final: evidence (match quality times
// what confirm_extremity_pairs returned) for the valid pairs it has.
double confidence_of(const ReldispObject &o, double evidence);

// Neighbouring regions of each camera that are the same object, and their
// unions.
struct RegionMatch {
  int left_first, left_count;
  int right_first, right_count;
  ReldispRegion left, right;
  double quality;  // 0..1: rows, widths and pictures agree
};

// The objects among the regions (each camera's sorted left to right), in the
// same left-to-right order in both views.  With views (may be null), a pair
// whose pictures disagree where it says they show the same thing is
// refused, and better agreement ranks a pair higher.
// skew: how far apart in time (s) the two views' frames were exposed, at
// most; a mover's sides move at their own speeds, so its width then
// differs between the views.
std::vector<RegionMatch> match_regions(const ReldispParams &params, int width,
                                       const ReldispRegion *left, int n_left,
                                       const ReldispRegion *right, int n_right,
                                       const StereoViews *views, double skew);

// When each camera's two differenced frames were exposed, by their
// timestamps (s): the extremities of a moving object come from both, the
// leading edge from the current frame, the trailing one from the
// reference.
struct ExposureTimes {
  double current[2];  // per camera (ReldispCamera)
  double reference[2];
};

class ObjectTracker {
 public:
  void reset();
  // The right camera's exposure minus the left's (s) that the pairs are
  // corrected for: the timestamps' skew plus the time offset, between the
  // current frames [0] and between the references [1].
  void skews(const ReldispParams &params, const ExposureTimes &times,
             double (&out)[2]) const;
  // Gives each object of the frame an id, brings its right-camera
  // extremities to the left camera's instants (the time offset added to
  // the timestamps' skew), smooths its disparity when smoothing is on (and
  // the distances from it), then updates the alignment estimates.  Returns
  // the skew used between the current frames, ns.
  int64_t update(const ReldispParams &params, int width, int64_t timestamp,
                 const ExposureTimes &times, ReldispObject *objects,
                 const bool *doubtful, uint32_t n_objects,
                 ReldispAlignment &alignment);

 private:
  // One view's extremities of a track as last seen, and their mean speed
  // over the last frame: what moves a view's extremities to the other
  // view's instant.
  struct EdgeMotion {
    double x0, x1, width;
    double time;             // exposure, s
    double speed;            // px/s
    double change;           // |change| of speed at the last frame, px/s
    double previous_change;  // the same a frame before
    // Each extremity's own speed over the last frame (x0, x1; px/s), and
    // its |change| from the frame before: a mover's two sides move at
    // their own speeds (a leg swinging forward, an arm back).
    double side_speed[2];
    double side_change[2];
    double interval;  // s: the last frame's
    bool has_side_speeds;
    bool has_speed;
    bool seen;
  };
  struct Track {
    uint32_t id;
    uint32_t age;
    int missed;
    double x, y;             // left view box centre, px
    double vx, vy;           // px/s
    double width, height;    // left view box
    double disparity;        // last raw disparity, px
    double disparity_speed;  // px/s
    bool has_disparity;
    EdgeMotion edges[2];  // per camera
    OneEuroFilter smoother;
  };
  void refresh_far_movers(const ReldispObject *objects, uint32_t n_objects,
                          ReldispAlignment &alignment);
  // Follows e to box, exposed at time (s); returns how far (px) a
  // correction by e.speed over skew may be off.
  static double follow_edges(EdgeMotion &e, const ReldispCameraMotion &box,
                             double time, bool continuous, double skew);
  // Brings the later view's extremities of o to the earlier view's
  // instants, each by its own side's speed (moved: the later view's edges,
  // other: the earlier view's); a side whose correction may be off by
  // more than a pixel is refused.  The caller measures the pairs again.
  static void correct_sides(const EdgeMotion &moved, const EdgeMotion &other,
                            const double (&skews)[2], ReldispObject &o);
  // The offset to add to the timestamps' skew: the estimate once it is
  // known and significant (when params ask for it), else the parameter.
  double time_offset(const ReldispParams &params) const;

  std::vector<Track> tracks_;
  uint32_t next_id_ = 1;
  bool have_time_ = false;
  int64_t last_time_ = 0;
  std::vector<double> vertical_offsets_;  // a ring of recent samples
  size_t vertical_next_ = 0;
  uint32_t vertical_samples_ = 0;
  std::vector<double> far_disparities_;  // a ring of recent disparities
  size_t far_next_ = 0;
  uint32_t far_samples_ = 0;
  TimeOffsetEstimator time_offset_;
};

}  // namespace reldisp
