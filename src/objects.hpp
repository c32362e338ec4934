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

#include "reldisp-core.h"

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

// Neighbouring regions of each camera that are the same object, and their
// unions.
struct RegionMatch {
  int left_first, left_count;
  int right_first, right_count;
  ReldispRegion left, right;
};

// The objects among the regions (each camera's sorted left to right), in the
// same left-to-right order in both views.
std::vector<RegionMatch> match_regions(const ReldispParams &params, int width,
                                       const ReldispRegion *left, int n_left,
                                       const ReldispRegion *right, int n_right);

class ObjectTracker {
 public:
  void reset();
  // Gives each object of the frame an id and, when smoothing is on, its
  // smoothed disparity (and the distances from it), then updates the
  // alignment estimates.
  void update(const ReldispParams &params, int width, int64_t timestamp,
              ReldispObject *objects, uint32_t n_objects,
              ReldispAlignment &alignment);

 private:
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
    OneEuroFilter smoother;
  };
  void refresh_far_movers(const ReldispObject *objects, uint32_t n_objects,
                          ReldispAlignment &alignment);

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
};

}  // namespace reldisp
