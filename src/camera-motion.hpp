// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Per-camera motion: |Y(t) - Y(t-1)|, Gaussian filter, threshold, and the
// sub-pixel box of each separate moving region.  A coarse pass over the whole
// frame (4x4 block sums of the difference, taken while the frame is copied
// as the next reference: block-grid.hpp) finds where anything moves; the
// full-resolution filter, threshold and projections then run only there
// (motion-profile.hpp), with thresholds from the estimated noise
// (noise-estimate.hpp).

#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "block-grid.hpp"
#include "motion-profile.hpp"
#include "noise-estimate.hpp"
#include "reldisp-core.h"

namespace reldisp {

// More regions than this in one camera are noise or texture, not objects:
// the largest are kept.
constexpr int kMaxRegions = RELDISP_MAX_REGIONS;

// A camera's noise between two frames and the thresholds made of it, grey
// levels.
struct CameraNoise {
  NoiseEstimate estimate;
  double threshold;        // on the filtered difference of a pixel
  double block_threshold;  // on a 4x4 block's mean difference
};

// With automatic thresholds, brings the two cameras' pixel thresholds to
// the same fraction of each camera's brightness (the higher one): the same
// moving edge must pass in both views, or the noisier camera's region is
// smaller and its extremities fall inside the cleaner one's.
void share_thresholds(const MotionSettings &settings, CameraNoise (&noise)[2]);

class CameraMotion {
 public:
  void reset();
  bool has_reference() const { return have_reference_; }
  int width() const { return width_; }
  int height() const { return height_; }

  // Throws std::bad_alloc; the frame was validated by the caller.  With
  // borrow, the frame itself becomes the reference: the caller keeps it
  // unchanged until the camera's next frame; else it is copied.
  void store_reference(const ReldispPlane &frame, bool borrow);

  // The noise of frame against the stored reference (same size) and the
  // thresholds it calls for; before analyse(frame), which replaces the
  // reference.
  CameraNoise measure_noise(const ReldispPlane &frame,
                            const MotionSettings &settings);

  // Differences frame against the stored reference with the thresholds of
  // noise (measure_noise(frame), perhaps shared: share_thresholds()), fills
  // out with the whole camera's motion (the union of the regions) and
  // regions with each region, left to right, and makes frame the new
  // reference (borrowed or copied, as above).  mask, when not null,
  // receives 255 for moving pixels and 0 elsewhere.
  void analyse(const ReldispPlane &frame, const MotionSettings &settings,
               const CameraNoise &noise, bool borrow, ReldispCameraMotion &out,
               std::vector<ReldispRegion> &regions, uint8_t *mask,
               int mask_stride);

  // Whether the reference is borrowed memory other than frame's (which
  // the caller is then free to let go of).
  bool borrows_other_than(const uint8_t *frame) const {
    return have_reference_ && reference_borrowed_ && reference_data_ != frame;
  }
  // Copies a borrowed reference into the camera's own memory.  Throws
  // std::bad_alloc.
  void own_reference();

  // A frame kept aside (copied) that may become the reference later
  // without being copied again: a faster camera's frame that came alone.
  // Throws std::bad_alloc; the frame has the reference's size.
  void hold(const ReldispPlane &frame);
  bool has_held() const { return have_held_; }
  // The held frame becomes the reference; or is let go.
  void use_held();
  void drop_held() { have_held_ = false; }

  // The frame and reference of the last analyse(): what its motion was
  // made of.  Valid until the analyzer's call returns (the reference is
  // the caller's previous frame, or the camera's own copy of it).
  const FramePair &last_pair() const { return last_pair_; }
  // Where the last analyse() found bands, as long as last_pair().
  BandBlocks last_bands() const { return grid_.band_blocks(); }

  // Asks for the rows the noise estimate of analyse(frame) reads, so that
  // they load while other work goes on.
  void prefetch_noise_samples(const ReldispPlane &frame) const;

 private:
  // The reference is data (the caller's when borrowed, else reference_).
  void set_reference(const uint8_t *data, ptrdiff_t stride, bool borrowed);
  // The noise of the difference as the thresholds use it, grey levels.
  struct NoiseLevels {
    double mean;             // of |d|
    double block_deviation;  // of a 4x4 block's mean |d|
  };
  static NoiseLevels noise_levels(const NoiseEstimate &noise);
  double automatic_threshold(const NoiseLevels &levels,
                             double noise_factor) const;
  FramePair pair_with(const ReldispPlane &frame) const;
  // Keeps noise's automatic thresholds among the recent frames' and, for a
  // frame far quieter than they were, gives it theirs.
  void hold_through_quiet_frame(CameraNoise &noise);
  // Each component's pixel box, with room for the filter and the sub-pixel
  // search, and which of them overlap.
  void make_boxes();

  bool have_reference_ = false;
  int width_ = 0;
  int height_ = 0;
  // The previous frame: the caller's (borrowed) or in reference_.  When
  // frames are copied, the current one goes into next_reference_ and the
  // two are swapped after each frame.
  const uint8_t *reference_data_ = nullptr;
  ptrdiff_t reference_stride_ = 0;
  bool reference_borrowed_ = false;
  std::vector<uint8_t> reference_;
  std::vector<uint8_t> next_reference_;
  bool have_held_ = false;
  std::vector<uint8_t> held_;

  // The automatic thresholds of the last frames measured, a ring.
  struct HeldThresholds {
    double pixel, block;
  };
  static constexpr int kRecentFrames = 9;
  std::array<HeldThresholds, kRecentFrames> recent_thresholds_{};
  int recent_count_ = 0;
  int recent_next_ = 0;

  FramePair last_pair_{};
  MotionFilter filter_;
  BlockGrid grid_;
  RegionProfiler profiler_;
  std::vector<PixelBox> boxes_;
  bool any_box_shared_ = false;
  std::vector<uint16_t> block_labels_;
  std::vector<int> order_;
};

// Gives m a region's box, borders and moving pixels (motion = 1); the
// camera-wide fields are left as they are.
void set_motion_box(ReldispCameraMotion &m, const ReldispRegion &region);

// The box around regions[0, n) (n >= 1), with the border flags of the
// regions that bound it and their moving pixels summed.
ReldispRegion region_union(const ReldispRegion *regions, size_t n);

}  // namespace reldisp
