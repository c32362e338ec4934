// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The time offset between two free-running cameras, estimated from the
// measurements themselves: when the right camera exposes later than its
// timestamp says by an offset, an object moving across the picture at an
// image speed v shows a disparity v x offset too small.  Within one object
// the true disparity changes slowly while the speed changes sign, so the
// offset is the slope of disparity against speed.

#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace reldisp {

class TimeOffsetEstimator {
 public:
  struct Estimate {
    bool known;
    double offset;          // s: how much later the right camera exposes
    double standard_error;  // s
    uint32_t samples;       // added so far
  };

  void reset();
  // One measured object at time (s, the left camera's): its track, its
  // image speed (px/s), its disparity before any correction for the
  // cameras' timing (px), and the skew its two frames' timestamps gave (s,
  // right minus left).
  void add(uint32_t track, double time, double speed, double raw_disparity,
           double timestamp_skew);
  // Fits the samples added so far: once per frame, after its objects.
  void refit();
  Estimate estimate() const { return estimate_; }

 private:
  // The samples of one stretch of a track, measured without a long gap:
  // they are one mover's.
  uint32_t stretch_of(uint32_t track, double time);

  struct Sample {
    uint32_t stretch;
    double speed;
    double disparity;  // with the timestamps' skew taken out
  };
  struct Stretch {
    uint32_t track, id;
    double last_time;
  };
  std::vector<Sample> ring_;
  std::vector<Stretch> stretches_;
  uint32_t next_stretch_ = 0;
  size_t next_ = 0;
  uint32_t samples_ = 0;
  Estimate estimate_{false, 0.0, 0.0, 0};
};

}  // namespace reldisp
