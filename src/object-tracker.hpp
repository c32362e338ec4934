// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Objects followed from frame to frame: ids kept, the two views brought to
// one instant, the disparity smoothed per object, and running estimates
// of the cameras' alignment.

#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "objects.hpp"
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
  // Whether a track whose disparity is settled lies over the left view's
  // columns [x0, x1) at disparity d, and not at other_d: a mover seen
  // there at that depth before, apart from the one at other_d; width
  // receives its box's.
  bool mover_known_at(double x0, double x1, double d, double other_d,
                      double &width) const;
  // The cameras' vertical offset as estimated so far (px; left minus
  // right), when it is known.
  bool vertical_offset_estimate(double &offset) const;
  // Forgets the estimates counted in pixels (the vertical offset, the far
  // movers' disparity): at another frame size they no longer hold.
  void forget_pixel_estimates();
  // Gives each object of the frame an id, brings its right-camera
  // extremities to the left camera's instants (the time offset added to
  // the timestamps' skew), smooths its disparity when smoothing is on (and
  // the distances from it), then updates the alignment estimates.  Returns
  // the skew used between the current frames, ns.
  int64_t update(const ReldispParams &params, int width, int64_t timestamp,
                 const ExposureTimes &times, ReldispObject *objects,
                 const bool *doubtful, uint32_t n_objects,
                 ReldispAlignment &alignment);
  // Once the frame's pairs are final: each valid object becomes its
  // track's last measurement; an invalid object, and a track that no
  // object took, whose last measurement still stands is held
  // (ReldispObject.held), the latter added at objects[n] while there is
  // room (capacity).  Returns the number of objects.
  uint32_t hold(const ReldispParams &params, int frame_width,
                ReldispObject *objects, uint32_t n, uint32_t capacity);

 private:
  static constexpr int kRestSamples = 16;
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
    // Its last valid object was beyond its disparity gate, taken on the
    // allowance for a turn: the disparity is some other mover's until the
    // measurements bear one out.
    bool disparity_in_doubt;
    EdgeMotion edges[2];  // per camera
    OneEuroFilter smoother;
    // Its last valid object, and the time (s) and frames since.
    ReldispObject measured;
    bool has_measured;
    double unmeasured_seconds;
    uint32_t unmeasured_frames;
    // The left box centres (px) of its last objects, measured or not,
    // and when (clock_, s), a ring: whether it stayed in place.
    double seen_x[kRestSamples];
    double seen_at[kRestSamples];
    uint32_t sightings;
  };
  // Where an object is in the left view, and its disparity (the boxes'
  // when it is not valid).
  struct Measure {
    double x, y, w, h, d;
  };
  // The frame's timing: the time since the last frame (s), the skews
  // used (s; [0] between the current frames, [1] the references), their
  // mean and the larger, and the mean skew by the timestamps alone.
  struct FrameTiming {
    const ExposureTimes *times;
    double dt;
    double skews[2];
    double skew, largest_skew, stamped_mean;
  };
  void predict(double dt);
  // Track t's object of this frame o is added to its ring.
  void record_sighting(Track &t, const ReldispObject &o) const;
  // Whether track t's last measurement still stands for it: recent, the
  // mover at rest away from the sides of the picture and its depth steady
  // since, and no valid object of the frame over most of box (the left
  // view's).
  bool still_holds(const ReldispParams &params, int frame_width, const Track &t,
                   const ReldispCameraMotion &box, const ReldispObject *objects,
                   uint32_t n) const;
  // Each object's track (an index in tracks_; new tracks are added for
  // objects no track takes).  An object that jumped in depth off a settled
  // track, and took no long-lived track of its own depth, is refused for
  // this frame.
  std::vector<int> associate(const ReldispParams &params, int width,
                             const FrameTiming &ft, ReldispObject *objects,
                             const bool *doubtful,
                             const std::vector<Measure> &measures);
  // Moves track t on to its object o: speeds, the views' extremities
  // followed, the pairs brought to one instant, the time offset's samples,
  // the disparity and its smoothing, the id.
  void follow(const ReldispParams &params, int width, const FrameTiming &ft,
              const Measure &m, Track &t, ReldispObject &o);
  // The vertical offset, the far movers and the time offset from the
  // frame's objects.
  void refresh_alignment(const ReldispParams &params,
                         const ReldispObject *objects, uint32_t n_objects,
                         ReldispAlignment &alignment);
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
  double last_dt_ = 0.0;  // s: the last frame's
  double clock_ = 0.0;    // s: the frames' times summed
  // Recent vertical offsets of objects' edges, kVerticalWindow of them.
  struct EdgeOffsets {
    std::vector<double> ring;
    size_t next = 0;
    uint32_t samples = 0;
    void add(double offset);
    bool known() const;
    double median() const;
  };
  // From objects clear of the borders (both edges), and from objects cut by
  // one border in both views (the other edge): used while the first are
  // too few.
  EdgeOffsets whole_edges_, cut_edges_;
  // The ones the estimate is taken from.
  const EdgeOffsets &vertical_edges() const;
  std::vector<double> far_disparities_;  // a ring of recent disparities
  size_t far_next_ = 0;
  uint32_t far_samples_ = 0;
  TimeOffsetEstimator time_offset_;
};

}  // namespace reldisp
