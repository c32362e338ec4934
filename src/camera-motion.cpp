// SPDX-License-Identifier: LGPL-2.1-or-later

#include "camera-motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "noise-estimate.hpp"

namespace reldisp {

namespace {

// Below this the automatic threshold would follow quantisation noise of
// clean or synthetic footage, where any change at all is real motion.
constexpr double kMinimumAutomaticThreshold = 4.0;

// A global change of brightness larger than this (a fraction) is an
// auto-exposure jump: compensating it is not exact (clipping, gamma), so the
// frame is flagged and not measured.  Smaller changes (flicker, slow
// exposure drift) are compensated.
constexpr double kBrightnessJump = 0.04;

// The coarse pass: a block moves when its mean |difference| is this many of
// its own noise deviations above the noise mean (or above half the pixel
// threshold, whichever is higher): a block inside anything the pixel test
// would find passes, and a frame of noise gives about one block in 10^5.
constexpr double kBlockNoiseFactor = 5.0;

// What compensation leaves over (the median signed difference, grey levels)
// beyond this is a change that is not a gain either: flagged too.
constexpr double kBrightnessChangeLevel = 1.5;

// Block noise up to this many times the spread that independent pixel
// noise gives is taken as independent noise.
constexpr double kIndependentSpread = 1.25;

// Grey levels: the most that compression is taken to widen a block's
// noise (JPEG at quality 50 with noisy sensors measures about 1.3).
constexpr double kMaxCompressionSpread = 3.0;

// Frames darker than this mean grey level share thresholds as if they were
// this bright.
constexpr double kDarkLevel = 32.0;

// A region divided from another mover (block-division.cpp) is one of its
// own when at least this many rows high (px).
constexpr double kLeastDividedRows = 16.0;

// A frame whose automatic pixel threshold is under this share of the
// median of the recent frames' is quieter than the camera: a compressed
// frame whose codec copied most blocks unchanged from the one before.
constexpr double kQuietFrameShare = 0.5;

}  // namespace

namespace {

// The frame's pixels, rows packed, into pixels.
void copy_rows(const ReldispPlane &frame, std::vector<uint8_t> &pixels) {
  pixels.resize(static_cast<size_t>(frame.width) * frame.height);
  for (int y = 0; y < frame.height; y++)
    std::memcpy(pixels.data() + static_cast<size_t>(y) * frame.width,
                frame.data + static_cast<ptrdiff_t>(y) * frame.stride,
                frame.width);
}

}  // namespace

void CameraMotion::reset() {
  recent_count_ = 0;
  recent_next_ = 0;
  have_reference_ = false;
  have_held_ = false;
  reference_borrowed_ = false;
  reference_data_ = nullptr;
  width_ = 0;
  height_ = 0;
}

void CameraMotion::set_reference(const uint8_t *data, ptrdiff_t stride,
                                 bool borrowed) {
  reference_data_ = data;
  reference_stride_ = stride;
  reference_borrowed_ = borrowed;
  have_reference_ = true;
}

void CameraMotion::store_reference(const ReldispPlane &frame, bool borrow) {
  have_reference_ = false;  // until it is stored
  width_ = frame.width;
  height_ = frame.height;
  if (borrow) {
    set_reference(frame.data, frame.stride, true);
    return;
  }
  copy_rows(frame, reference_);
  set_reference(reference_.data(), frame.width, false);
}

void CameraMotion::hold(const ReldispPlane &frame) {
  have_held_ = false;  // until it is copied
  copy_rows(frame, held_);
  have_held_ = true;
}

void CameraMotion::use_held() {
  if (!have_held_) return;
  std::swap(reference_, held_);
  set_reference(reference_.data(), width_, false);
  have_held_ = false;
}

void CameraMotion::own_reference() {
  if (!have_reference_ || !reference_borrowed_) return;
  const ReldispPlane borrowed{reference_data_, width_, height_,
                              static_cast<int>(reference_stride_)};
  store_reference(borrowed, false);
}

FramePair CameraMotion::pair_with(const ReldispPlane &frame) const {
  return {frame.data,        frame.stride, reference_data_,
          reference_stride_, width_,       height_};
}

void CameraMotion::prefetch_noise_samples(const ReldispPlane &frame) const {
  if (!have_reference_ || frame.width != width_ || frame.height != height_)
    return;
  reldisp::prefetch_noise_samples(pair_with(frame));
}

CameraMotion::NoiseLevels CameraMotion::noise_levels(
    const NoiseEstimate &noise) {
  // Independent pixel noise of deviation sigma: |d| has mean sigma *
  // sqrt(2 / pi), and a block's mean of it the pixels' deviation over
  // kBlockSize.  Compressed video is wider than that at the block scale,
  // which the measured block deviation shows.
  NoiseLevels levels;
  levels.mean = kHalfNormalMean * noise.sigma;
  // Up to kIndependentSpread times the model the measured spread is the
  // model's with sampling error and faint motion in it; from twice the
  // model it is the measured one; in between, a blend, so that thresholds
  // do not jump.  Never more than kMaxCompressionSpread beyond the model:
  // compression at webcam qualities stays well inside it, and a picture
  // full of motion does not blind the camera.
  const double model = kHalfNormalDeviation * noise.sigma / kBlockSize;
  const double measured =
      std::min(noise.block_deviation, model + kMaxCompressionSpread);
  const double excess = measured - kIndependentSpread * model;
  levels.block_deviation =
      excess <= 0
          ? model
          : std::min(measured, model + excess / (2.0 - kIndependentSpread));
  return levels;
}

double CameraMotion::automatic_threshold(const NoiseLevels &levels,
                                         double noise_factor) const {
  // The filter keeps the mean of |d| and averages it over an area of
  // 1 / energy pixels, against the block's kBlockSize^2: its spread is the
  // block's scaled by the square root of the ratio.
  const double deviation =
      levels.block_deviation * kBlockSize * std::sqrt(filter_.energy);
  return std::max(kMinimumAutomaticThreshold,
                  levels.mean + noise_factor * deviation);
}

void CameraMotion::make_boxes() {
  const int pad = filter_.radius + 2;
  boxes_.clear();
  for (const BlockComponent &c : grid_.components()) {
    // The grown blocks join the pieces of a mover; what moves is measured
    // around its moving blocks, one block beyond them for motion too faint
    // to make its own block move.
    const int bx0 = std::max(c.x0, c.active_x0 - 1);
    const int by0 = std::max(c.y0, c.active_y0 - 1);
    const int bx1 = std::min(c.x1, c.active_x1 + 1);
    const int by1 = std::min(c.y1, c.active_y1 + 1);
    PixelBox b;
    b.x0 = std::max(0, bx0 * kBlockSize - pad);
    b.y0 = std::max(0, by0 * kBlockSize - pad);
    b.x1 = std::min(width_, bx1 * kBlockSize + pad);
    b.y1 = std::min(height_, by1 * kBlockSize + pad);
    b.shared = false;
    boxes_.push_back(b);
  }
  any_box_shared_ = false;
  for (size_t i = 0; i < boxes_.size(); i++)
    for (size_t j = i + 1; j < boxes_.size(); j++) {
      PixelBox &a = boxes_[i], &b = boxes_[j];
      if (a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1) {
        a.shared = b.shared = true;
        any_box_shared_ = true;
      }
    }
}

CameraNoise CameraMotion::measure_noise(const ReldispPlane &frame,
                                        const MotionSettings &settings) {
  filter_.prepare(settings.blur_sigma);
  CameraNoise noise;
  noise.estimate = estimate_noise(pair_with(frame));
  const NoiseLevels levels = noise_levels(noise.estimate);
  noise.threshold = settings.threshold > 0
                        ? settings.threshold
                        : automatic_threshold(levels, settings.noise_factor);
  const double block_noise =
      levels.mean + std::min(kBlockNoiseFactor, settings.noise_factor) *
                        levels.block_deviation;
  noise.block_threshold =
      std::min(noise.threshold, std::max(0.5 * noise.threshold, block_noise));
  if (settings.threshold <= 0) hold_through_quiet_frame(noise);
  return noise;
}

// A frame whose codec copied most blocks from the one before measures next
// to no noise, and a threshold from it lets the few blocks it did code
// through as motion: on the plaza footage 95 of 795 frames measured the
// floor of 4 grey levels where the others measured 14, and in them specks
// joined seven people into two regions.  Such a frame takes the thresholds
// of the median of the recent frames (its own among them); a camera that
// grew quieter (more light) is followed once half of them are.
void CameraMotion::hold_through_quiet_frame(CameraNoise &noise) {
  recent_thresholds_[recent_next_] = {noise.threshold, noise.block_threshold};
  recent_next_ = (recent_next_ + 1) % kRecentFrames;
  recent_count_ = std::min(recent_count_ + 1, kRecentFrames);
  std::array<HeldThresholds, kRecentFrames> sorted = recent_thresholds_;
  const auto middle = sorted.begin() + recent_count_ / 2;
  std::nth_element(sorted.begin(), middle, sorted.begin() + recent_count_,
                   [](const HeldThresholds &a, const HeldThresholds &b) {
                     return a.pixel < b.pixel;
                   });
  if (noise.threshold < kQuietFrameShare * middle->pixel) {
    noise.threshold = middle->pixel;
    noise.block_threshold = middle->block;
  }
}

void share_thresholds(const MotionSettings &settings, CameraNoise (&noise)[2]) {
  if (settings.threshold > 0) return;
  // A dark frame's brightness says little about its contrast.
  auto brightness = [](const CameraNoise &n) {
    return std::max(kDarkLevel, n.estimate.level);
  };
  const double relative = std::max(noise[0].threshold / brightness(noise[0]),
                                   noise[1].threshold / brightness(noise[1]));
  for (CameraNoise &n : noise)
    n.threshold = std::max(n.threshold, relative * brightness(n));
}

void CameraMotion::analyse(const ReldispPlane &frame,
                           const MotionSettings &settings,
                           const CameraNoise &noise, bool borrow,
                           ReldispCameraMotion &out,
                           std::vector<ReldispRegion> &regions, uint8_t *mask,
                           int mask_stride) {
  filter_.prepare(settings.blur_sigma);
  const int w = width_;
  const int h = height_;
  const FramePair pair = pair_with(frame);
  last_pair_ = pair;
  const double threshold = noise.threshold;
  // The filtered difference is in 1/256 grey levels; a pixel's own
  // difference (whole grey levels) passes when it is above the threshold.
  Thresholds thresholds;
  thresholds.filtered_q8 =
      static_cast<uint16_t>(std::min(65280L, std::lround(threshold * 256.0)));
  thresholds.raw_minimum =
      static_cast<uint8_t>(std::min(255, thresholds.filtered_q8 / 256 + 1));
  const double block_threshold = std::min(threshold, noise.block_threshold);
  if (!borrow) next_reference_.resize(static_cast<size_t>(w) * h);
  grid_.mark_moving(pair, noise.estimate.gain_q8, block_threshold,
                    borrow ? nullptr : next_reference_.data());
  const int merge_blocks =
      (settings.merge_distance + 2 * kBlockSize - 1) / (2 * kBlockSize);
  grid_.find_components(merge_blocks, settings.single_region);
  make_boxes();
  // Which component each block belongs to, for the shared boxes.
  if (any_box_shared_) grid_.label_blocks(block_labels_);

  if (mask)
    for (int y = 0; y < h; y++)
      std::memset(mask + static_cast<ptrdiff_t>(y) * mask_stride, 0, w);

  // The largest components first, so that a frame of specks still measures
  // the movers.
  const std::vector<BlockComponent> &components = grid_.components();
  order_.resize(components.size());
  for (size_t i = 0; i < order_.size(); i++) order_[i] = static_cast<int>(i);
  std::sort(order_.begin(), order_.end(), [&components](int a, int b) {
    const BlockComponent &p = components[a], &q = components[b];
    return (p.x1 - p.x0) * (p.y1 - p.y0) > (q.x1 - q.x0) * (q.y1 - q.y0);
  });
  const ProfileInput input{pair,       &filter_, noise.estimate.gain_q8,
                           thresholds, &grid_,   block_labels_.data()};
  regions.clear();
  for (int i : order_) {
    if (regions.size() >= static_cast<size_t>(kMaxRegions)) break;
    if (components[i].band) continue;
    ReldispRegion region;
    if (!profiler_.measure(input, boxes_[i], std::min<int>(i, kNoLabel - 1),
                           settings, mask, mask_stride, region))
      continue;
    // What a division leaves a few rows high is what its blocks held above
    // the pixels' threshold: noise, a sliver, no mover of its own.
    const bool divided =
        components[i].divided_left || components[i].divided_right;
    if (divided && region.y1 - region.y0 < kLeastDividedRows) continue;
    region.left_divided = components[i].divided_left;
    region.right_divided = components[i].divided_right;
    region.left_at_border |= region.left_divided;
    region.right_at_border |= region.right_divided;
    regions.push_back(region);
  }
  std::sort(regions.begin(), regions.end(),
            [](const ReldispRegion &a, const ReldispRegion &b) {
              return a.x0 < b.x0;
            });
  if (borrow) {
    set_reference(frame.data, frame.stride, true);
  } else {
    std::swap(reference_, next_reference_);
    set_reference(reference_.data(), w, false);
  }

  std::memset(&out, 0, sizeof(out));
  out.threshold = threshold;
  out.noise_sigma = noise.estimate.sigma;
  out.brightness_gain = noise.estimate.gain;
  out.brightness_shift = noise.estimate.shift;
  // An exposure jump moves every pixel: the whole frame "moves", so no
  // extremity in it means anything.
  out.brightness_change =
      std::fabs(noise.estimate.gain - 1.0) > kBrightnessJump ||
      std::fabs(noise.estimate.shift) >= kBrightnessChangeLevel;
  if (regions.empty()) return;

  // The camera's motion is the union of its regions.
  set_motion_box(out, region_union(regions.data(), regions.size()));
}

void set_motion_box(ReldispCameraMotion &m, const ReldispRegion &region) {
  m.motion = 1;
  m.x0 = region.x0;
  m.y0 = region.y0;
  m.x1 = region.x1;
  m.y1 = region.y1;
  m.moving_pixels = region.moving_pixels;
  m.left_at_border = region.left_at_border;
  m.right_at_border = region.right_at_border;
  m.top_at_border = region.top_at_border;
  m.bottom_at_border = region.bottom_at_border;
  m.left_divided = region.left_divided;
  m.right_divided = region.right_divided;
}

ReldispRegion region_union(const ReldispRegion *regions, size_t n) {
  ReldispRegion u = regions[0];
  for (size_t k = 1; k < n; k++) {
    const ReldispRegion &g = regions[k];
    if (g.x0 < u.x0) {
      u.x0 = g.x0;
      u.left_at_border = g.left_at_border;
      u.left_divided = g.left_divided;
    }
    if (g.x1 > u.x1) {
      u.x1 = g.x1;
      u.right_at_border = g.right_at_border;
      u.right_divided = g.right_divided;
    }
    if (g.y0 < u.y0) {
      u.y0 = g.y0;
      u.top_at_border = g.top_at_border;
    }
    if (g.y1 > u.y1) {
      u.y1 = g.y1;
      u.bottom_at_border = g.bottom_at_border;
    }
    u.moving_pixels += g.moving_pixels;
  }
  return u;
}

}  // namespace reldisp
