// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The C API: validation and the stereo frame state machine; the conjugate
// pairs are object-finding's.  Every entry point catches what C++ may
// throw.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <new>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "camera-motion.hpp"
#include "depth-check.hpp"
#include "lens.hpp"
#include "object-finding.hpp"
#include "object-tracker.hpp"
#include "objects.hpp"
#include "reldisp-core.h"

namespace {

struct CalibrationPoint {
  double disparity;  // measured, before disparity_offset
  double distance;
};

}  // namespace

struct _ReldispAnalyzer {
  ReldispParams params;
  reldisp::CameraMotion cameras[2];
  std::vector<ReldispRegion> regions[2];
  reldisp::DepthCheck depth_check;
  reldisp::ObjectTracker tracker;
  bool have_time = false;
  int64_t reference_time = 0;
  // When each camera's reference frame was exposed (ns).
  int64_t reference_exposure[2] = {0, 0};
  // When each camera's held frame (CameraMotion::hold) was exposed (ns).
  int64_t held_exposure[2] = {0, 0};
  // The nearest valid object's recent disparities (the same id, oldest
  // first), for calibration.
  bool have_nearest = false;
  uint32_t nearest_id = 0;
  std::vector<double> nearest_disparities;
  int nearest_width = 0;
  std::vector<CalibrationPoint> calibration_points;
  ReldispFrameKeeping keeping = RELDISP_FRAMES_COPIED;
  std::string last_error;
};

namespace {

constexpr double kPi = 3.14159265358979323846;

// Calibration uses the median disparity of the nearest object over this
// many recent frames (half a second at 30 frames per second): steadier than
// one frame, and still the object where it stands now.
constexpr size_t kCalibrationFrames = 15;

// Cameras further apart in time than this are not one stereo pair.
constexpr int64_t kMaxTimeOffsetNs = 1000000000;

reldisp::MotionSettings motion_settings(const ReldispParams &p) {
  return {p.blur_sigma,    p.threshold, p.noise_factor,   p.min_pixels,
          p.border_margin, p.min_area,  p.merge_distance, !p.separate_objects};
}

bool finite_in(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

const char *check_params(const ReldispParams &p) {
  if (!finite_in(p.blur_sigma, 0.0, 20.0))
    return "blur_sigma must be between 0 and 20";
  if (p.threshold < 0 || p.threshold > 255)
    return "threshold must be between 0 (automatic) and 255";
  if (!finite_in(p.noise_factor, 0.5, 100.0))
    return "noise_factor must be between 0.5 and 100";
  if (p.min_pixels < 1 || p.min_pixels > RELDISP_MAX_FRAME_SIDE)
    return "min_pixels must be between 1 and 16384";
  if (p.border_margin < 0 || p.border_margin > RELDISP_MAX_FRAME_SIDE)
    return "border_margin must be between 0 and 16384";
  if (!finite_in(p.vertical_tolerance, 0.0, RELDISP_MAX_FRAME_SIDE))
    return "vertical_tolerance must be between 0 and 16384";
  if (!finite_in(p.baseline, 0.0, 1000.0))
    return "baseline must be between 0 (unknown) and 1000 metres";
  if (!std::isfinite(p.hfov) || p.hfov < 0.0 || p.hfov >= 180.0)
    return "hfov must be 0 (unknown) or between 0 and 180 degrees, exclusive";
  if (!finite_in(p.disparity_offset, -RELDISP_MAX_FRAME_SIDE,
                 RELDISP_MAX_FRAME_SIDE))
    return "disparity_offset must be between -16384 and 16384";
  if (p.max_frame_gap_ns < 0) return "max_frame_gap_ns must not be negative";
  if (p.min_area < 1 || p.min_area > 1 << 24)
    return "min_area must be between 1 and 16777216";
  if (p.merge_distance < 0 || p.merge_distance > 256)
    return "merge_distance must be between 0 and 256";
  if (p.max_objects < 1 || p.max_objects > RELDISP_MAX_OBJECTS)
    return "max_objects must be between 1 and 16";
  if (!finite_in(p.min_disparity, -RELDISP_MAX_FRAME_SIDE,
                 RELDISP_MAX_FRAME_SIDE))
    return "min_disparity must be between -16384 and 16384";
  if (!finite_in(p.max_disparity, 0.0, RELDISP_MAX_FRAME_SIDE))
    return "max_disparity must be between 0 (half the width) and 16384";
  if (p.max_disparity > 0.0 && p.max_disparity < p.min_disparity)
    return "max_disparity must not be below min_disparity";
  if (!finite_in(p.vertical_offset, -RELDISP_MAX_FRAME_SIDE,
                 RELDISP_MAX_FRAME_SIDE))
    return "vertical_offset must be between -16384 and 16384";
  if (!finite_in(p.distance_scale, 0.0, 1e9))
    return "distance_scale must be between 0 (unknown) and 1e9";
  if (!finite_in(p.smoothing, 0.0, 60.0))
    return "smoothing must be between 0 (off) and 60 seconds";
  if (!finite_in(p.smoothing_beta, 0.0, 100.0))
    return "smoothing_beta must be between 0 and 100";
  if (p.time_offset_ns < -kMaxTimeOffsetNs ||
      p.time_offset_ns > kMaxTimeOffsetNs)
    return "time_offset_ns must be between -1 s and 1 s";
  if (!finite_in(p.k1, -1.0, 1.0) || !finite_in(p.k2, -1.0, 1.0))
    return "k1 and k2 must be between -1 and 1";
  if (!finite_in(p.min_confidence, 0.0, 1.0))
    return "min_confidence must be between 0 and 1";
  if (!finite_in(p.hold_time, 0.0, 2.5))
    return "hold_time must be between 0 (never) and 2.5 seconds (as long "
           "as an unseen track is kept)";
  if ((p.k1 != 0.0 || p.k2 != 0.0) && !(p.hfov > 0.0))
    return "k1 and k2 need hfov: the focal length that normalises the "
           "image coordinates comes from it";
  return nullptr;
}

const char *check_plane(const ReldispPlane *plane) {
  if (!plane->data) return "data is NULL";
  if (plane->width < 1 || plane->height < 1)
    return "width and height must be at least 1";
  if (plane->width > RELDISP_MAX_FRAME_SIDE ||
      plane->height > RELDISP_MAX_FRAME_SIDE)
    return "width or height is larger than 16384";
  if (plane->stride < plane->width) return "stride is smaller than width";
  return nullptr;
}

// The nearest valid object's recent disparities, for calibration.
void remember_nearest(ReldispAnalyzer *a, int width,
                      const ReldispResult *result) {
  a->have_nearest = result->n_objects > 0 && result->objects[0].valid;
  if (!a->have_nearest) return;
  const ReldispObject &o = result->objects[0];
  if (o.id != a->nearest_id) a->nearest_disparities.clear();
  if (a->nearest_disparities.size() >= kCalibrationFrames)
    a->nearest_disparities.erase(a->nearest_disparities.begin());
  a->nearest_disparities.push_back(o.raw_disparity);
  a->nearest_id = o.id;
  a->nearest_width = width;
}

void clear_mask(uint8_t *mask, int stride, int width, int height) {
  if (!mask || width <= 0) return;
  for (int y = 0; y < height; y++)
    std::memset(mask + static_cast<ptrdiff_t>(y) * stride, 0, width);
}

ReldispStatus fail(ReldispAnalyzer *a, ReldispStatus status,
                   const std::string &message) {
  a->last_error = message;
  return status;
}

// Cameras at different rates: a frame of the faster camera that comes with
// none of the slower one's is not analysed, but it may make the better
// reference, the one exposed nearest the slower camera's reference.  Both
// differences then span about the same interval, so both views' trailing
// extremities are seen at about one instant and the regions agree in
// width.  The frame is held (copied) until the camera's next frame shows
// whether it was passed on: the same frame offered again (as an
// aggregator repeats what it has not paired) is analysed as the current
// one.  Frames of equal rates, or without times, are never held.
void hold_unpaired_frame(ReldispAnalyzer *a, int camera,
                         const ReldispPlane &frame, int64_t exposure) {
  const int other = 1 - camera;
  reldisp::CameraMotion &motion = a->cameras[camera];
  if (!motion.has_reference() || !a->cameras[other].has_reference() ||
      frame.width != motion.width() || frame.height != motion.height())
    return;
  const int64_t target = a->reference_exposure[other];
  const int64_t best = motion.has_held() ? a->held_exposure[camera]
                                         : a->reference_exposure[camera];
  if (std::llabs(exposure - target) >= std::llabs(best - target)) return;
  motion.hold(frame);
  a->held_exposure[camera] = exposure;
}

// Before a stereo frame is analysed: a held frame other than the current
// one becomes its camera's reference.
void use_held_frames(ReldispAnalyzer *a, const int64_t exposures[2]) {
  for (int c = 0; c < 2; c++) {
    reldisp::CameraMotion &motion = a->cameras[c];
    if (motion.has_held() && a->held_exposure[c] < exposures[c]) {
      motion.use_held();
      a->reference_exposure[c] = a->held_exposure[c];
    }
    motion.drop_held();
  }
}

// exposures: when each frame was exposed (ns), as their timestamps give it.
ReldispStatus process(ReldispAnalyzer *a, const ReldispPlane *left,
                      const ReldispPlane *right, int64_t timestamp,
                      const int64_t exposures[2], uint8_t *left_mask,
                      int left_mask_stride, uint8_t *right_mask,
                      int right_mask_stride, ReldispResult *result) {
  std::memset(result, 0, sizeof(*result));
  result->timestamp_ns = timestamp;
  result->state = RELDISP_FRAME_STALE;

  const ReldispPlane *frames[2] = {left, right};
  const char *names[2] = {"left", "right"};
  for (int c = 0; c < 2; c++) {
    if (!frames[c]) continue;
    if (const char *why = check_plane(frames[c]))
      return fail(a, RELDISP_ERROR_INVALID_FRAME,
                  std::string(names[c]) + " frame: " + why);
  }
  if (left && right &&
      (left->width != right->width || left->height != right->height))
    return fail(a, RELDISP_ERROR_SIZE_MISMATCH,
                "left frame is " + std::to_string(left->width) + "x" +
                    std::to_string(left->height) + " but right frame is " +
                    std::to_string(right->width) + "x" +
                    std::to_string(right->height));

  const ReldispPlane *any = left ? left : right;
  const int width = any ? any->width : a->cameras[0].width();
  const int height = any ? any->height : a->cameras[0].height();
  uint8_t *masks[2] = {left_mask, right_mask};
  const int mask_strides[2] = {left_mask_stride, right_mask_stride};
  for (int c = 0; c < 2; c++) {
    if (masks[c] && mask_strides[c] < width)
      return fail(a, RELDISP_ERROR_INVALID_ARGUMENT,
                  std::string(names[c]) + " mask stride is smaller than width");
  }
  result->width = width;
  result->height = height;
  a->last_error.clear();

  if (!left || !right) {
    // The masks' size is known only from a frame given now.
    if (any)
      for (int c = 0; c < 2; c++)
        clear_mask(masks[c], mask_strides[c], width, height);
    if (any)
      hold_unpaired_frame(a, left ? 0 : 1, *any, exposures[left ? 0 : 1]);
    return RELDISP_OK;
  }

  const bool timed = timestamp >= 0 && a->have_time;
  const bool time_broken =
      timed && (timestamp < a->reference_time ||
                (a->params.max_frame_gap_ns > 0 &&
                 timestamp - a->reference_time > a->params.max_frame_gap_ns));
  const bool have_references =
      a->cameras[0].has_reference() && a->cameras[1].has_reference();
  const bool size_changed =
      have_references &&
      (a->cameras[0].width() != width || a->cameras[0].height() != height);

  const bool borrow = a->keeping == RELDISP_FRAMES_KEPT_BY_CALLER;
  if (!have_references || size_changed || time_broken) {
    result->state = size_changed  ? RELDISP_FRAME_RESET_SIZE
                    : time_broken ? RELDISP_FRAME_RESET_TIME
                                  : RELDISP_FRAME_FIRST;
    if (size_changed) a->tracker.forget_pixel_estimates();
    for (int c = 0; c < 2; c++) {
      a->cameras[c].reset();
      a->cameras[c].store_reference(*frames[c], borrow);
      a->reference_exposure[c] = exposures[c];
      clear_mask(masks[c], mask_strides[c], width, height);
    }
  } else {
    result->state = RELDISP_FRAME_ANALYSED;
    use_held_frames(a, exposures);
    const reldisp::MotionSettings settings = motion_settings(a->params);
    for (int c = 0; c < 2; c++)
      a->cameras[c].prefetch_noise_samples(*frames[c]);
    reldisp::CameraNoise noise[2];
    for (int c = 0; c < 2; c++)
      noise[c] = a->cameras[c].measure_noise(*frames[c], settings);
    reldisp::share_thresholds(settings, noise);
    for (int c = 0; c < 2; c++) {
      // Analysing also makes the frame the camera's next reference.
      a->cameras[c].analyse(*frames[c], settings, noise[c], borrow,
                            result->cameras[c], a->regions[c], masks[c],
                            mask_strides[c]);
    }
    const reldisp::Lens lens = reldisp::lens_of(a->params, width, height);
    if (lens.distorts())
      for (int c = 0; c < 2; c++) {
        ReldispCameraMotion &m = result->cameras[c];
        if (m.motion) reldisp::undistort_box(lens, m.x0, m.y0, m.x1, m.y1);
        for (ReldispRegion &g : a->regions[c])
          reldisp::undistort_box(lens, g.x0, g.y0, g.x1, g.y1);
      }
    reldisp::ExposureTimes times;
    for (int c = 0; c < 2; c++) {
      times.current[c] = exposures[c] * 1e-9;
      times.reference[c] = a->reference_exposure[c] * 1e-9;
      a->reference_exposure[c] = exposures[c];
    }
    // The pictures say whether a pair shows one thing; with a lens model the
    // boxes are no longer picture coordinates.
    const reldisp::StereoViews views{
        *frames[0],
        *frames[1],
        {a->cameras[0].last_pair(), a->cameras[1].last_pair()},
        noise[0].block_threshold,
        {a->cameras[0].last_bands(), a->cameras[1].last_bands()}};
    // The cameras' vertical offset as the objects so far show it, once
    // they do, unless the user's is to be kept.
    ReldispParams used = a->params;
    double estimate = 0.0;
    if (a->params.estimate_vertical_offset &&
        a->tracker.vertical_offset_estimate(estimate))
      used.vertical_offset = estimate;
    reldisp::ObjectFinding finding{used, a->regions, a->depth_check,
                                   a->tracker};
    reldisp::find_objects(finding, width, timestamp, times,
                          lens.distorts() ? nullptr : &views, result);
    result->alignment.vertical_offset_used = used.vertical_offset;
    remember_nearest(a, width, result);
  }
  a->have_time = timestamp >= 0;
  a->reference_time = timestamp;
  return RELDISP_OK;
}

double metric_scale(const ReldispParams &p, int width) {
  if (p.distance_scale > 0.0) return p.distance_scale;
  if (p.baseline > 0.0 && p.hfov > 0.0)
    return (width * 0.5) / std::tan(p.hfov * kPi / 360.0) * p.baseline;
  return 0.0;
}

ReldispStatus calibrate(ReldispAnalyzer *a, double distance,
                        ReldispCalibration *out) {
  if (!(std::isfinite(distance) && distance > 0.0))
    return fail(a, RELDISP_ERROR_INVALID_ARGUMENT,
                "the calibration distance must be a positive number of metres");
  if (!a->have_nearest)
    return fail(a, RELDISP_ERROR_NOT_READY,
                "no object with a valid disparity in the last frame to "
                "calibrate on");
  ReldispParams p = a->params;
  std::vector<double> recent = a->nearest_disparities;
  std::sort(recent.begin(), recent.end());
  const double d = recent[recent.size() / 2];
  const CalibrationPoint point{d, distance};
  ReldispCalibration c{};
  c.distance = distance;
  c.disparity = d;

  // An earlier point at a clearly different distance: both unknowns from
  // Z1 (d1 + o) = Z2 (d2 + o) = S.
  const CalibrationPoint *other = nullptr;
  for (const CalibrationPoint &q : a->calibration_points)
    if (std::fabs(q.distance - distance) >=
        0.1 * std::max(q.distance, distance))
      other = &q;
  const double scale = metric_scale(p, a->nearest_width);
  if (other) {
    const double o = (distance * d - other->distance * other->disparity) /
                     (other->distance - distance);
    const double s = distance * (d + o);
    if (!(std::isfinite(o) && std::isfinite(s) && s > 0.0 &&
          other->disparity + o > 0.0))
      return fail(a, RELDISP_ERROR_INVALID_ARGUMENT,
                  "the two calibration points contradict each other (the "
                  "nearer one must show the larger disparity)");
    p.disparity_offset = o;
    p.distance_scale = s;
    c.solved_scale = c.solved_offset = 1;
    c.points = 2;
  } else if (scale > 0.0) {
    p.disparity_offset = scale / distance - d;
    c.solved_offset = 1;
    c.points = 1;
  } else {
    const double corrected = d + p.disparity_offset;
    if (!(corrected > 0.0))
      return fail(a, RELDISP_ERROR_INVALID_ARGUMENT,
                  "the object's disparity (with disparity_offset) is not "
                  "positive, so no scale puts it at a finite distance");
    p.distance_scale = distance * corrected;
    c.solved_scale = 1;
    c.points = 1;
  }
  if (const char *why = check_params(p))
    return fail(a, RELDISP_ERROR_INVALID_ARGUMENT,
                std::string("calibration gives unusable values: ") + why);
  a->params = p;
  // The latest point, and the one it was paired with, for a next call.
  std::vector<CalibrationPoint> kept;
  if (other) kept.push_back(*other);
  kept.push_back(point);
  a->calibration_points = kept;
  c.distance_scale = p.distance_scale;
  c.disparity_offset = p.disparity_offset;
  if (out) *out = c;
  a->last_error.clear();
  return RELDISP_OK;
}

template <typename F>
ReldispStatus guarded(ReldispAnalyzer *a, F &&body) {
  try {
    return body();
  } catch (const std::bad_alloc &) {
    return fail(a, RELDISP_ERROR_NO_MEMORY, "out of memory");
  } catch (const cv::Exception &e) {
    return fail(a, RELDISP_ERROR_INTERNAL,
                std::string("OpenCV error: ") + e.what());
  } catch (const std::exception &e) {
    return fail(a, RELDISP_ERROR_INTERNAL, e.what());
  } catch (...) {
    return fail(a, RELDISP_ERROR_INTERNAL, "unknown exception");
  }
}

// With frames kept by the caller, a camera's reference may only be the
// last frame given for it.  Where a frame given now did not become the
// reference (a stale stereo frame, an error), the one the caller may now
// let go of is copied; failing that, the motion state is forgotten.
ReldispStatus keep_replaced_frames(ReldispAnalyzer *a, const ReldispPlane *left,
                                   const ReldispPlane *right,
                                   ReldispStatus status) {
  const ReldispPlane *frames[2] = {left, right};
  for (int c = 0; c < 2; c++) {
    if (!frames[c] || !a->cameras[c].borrows_other_than(frames[c]->data))
      continue;
    try {
      a->cameras[c].own_reference();
    } catch (const std::bad_alloc &) {
      a->cameras[0].reset();
      a->cameras[1].reset();
      if (status == RELDISP_OK)
        status = fail(a, RELDISP_ERROR_NO_MEMORY,
                      "out of memory copying a previous frame; the motion "
                      "state was reset");
    }
  }
  return status;
}

}  // namespace

extern "C" {

void reldisp_params_init_defaults(ReldispParams *params) {
  if (!params) return;
  std::memset(params, 0, sizeof(*params));
  params->blur_sigma = 1.0;
  params->threshold = 0;
  params->noise_factor = 8.0;
  params->min_pixels = 4;
  params->border_margin = 2;
  params->vertical_tolerance = 12.0;
  params->baseline = 0.0;
  params->hfov = 0.0;
  params->disparity_offset = 0.0;
  params->max_frame_gap_ns = 500 * INT64_C(1000000);
  params->min_area = 24;
  params->merge_distance = 16;
  params->max_objects = 8;
  params->min_disparity = -32.0;
  params->max_disparity = 0.0;
  params->vertical_offset = 0.0;
  params->distance_scale = 0.0;
  params->smoothing = 0.0;
  params->smoothing_beta = 0.02;
  params->separate_objects = 1;
  params->time_offset_ns = 0;
  params->estimate_time_offset = 1;
  params->k1 = 0.0;
  params->k2 = 0.0;
  params->min_confidence = 0.2;
  params->estimate_vertical_offset = 1;
  params->hold_time = 0.5;
}

ReldispStatus reldisp_params_validate(const ReldispParams *params,
                                      const char **message) {
  const char *why = params ? check_params(*params) : "params is NULL";
  if (message) *message = why ? why : "";
  return why ? RELDISP_ERROR_INVALID_PARAMS : RELDISP_OK;
}

ReldispAnalyzer *reldisp_analyzer_new(const ReldispParams *params,
                                      const char **error_message) {
  ReldispParams chosen;
  if (params) {
    chosen = *params;
  } else {
    reldisp_params_init_defaults(&chosen);
  }
  if (const char *why = check_params(chosen)) {
    if (error_message) *error_message = why;
    return nullptr;
  }
  ReldispAnalyzer *a = new (std::nothrow) ReldispAnalyzer;
  if (!a) {
    if (error_message) *error_message = "out of memory";
    return nullptr;
  }
  a->params = chosen;
  if (error_message) *error_message = "";
  return a;
}

void reldisp_analyzer_free(ReldispAnalyzer *analyzer) { delete analyzer; }

ReldispStatus reldisp_analyzer_set_params(ReldispAnalyzer *analyzer,
                                          const ReldispParams *params) {
  if (!analyzer) return RELDISP_ERROR_INVALID_ARGUMENT;
  if (!params)
    return fail(analyzer, RELDISP_ERROR_INVALID_ARGUMENT, "params is NULL");
  if (const char *why = check_params(*params))
    return fail(analyzer, RELDISP_ERROR_INVALID_PARAMS, why);
  analyzer->params = *params;
  analyzer->last_error.clear();
  return RELDISP_OK;
}

void reldisp_analyzer_get_params(const ReldispAnalyzer *analyzer,
                                 ReldispParams *params) {
  if (analyzer && params) *params = analyzer->params;
}

void reldisp_analyzer_reset(ReldispAnalyzer *analyzer) {
  if (!analyzer) return;
  analyzer->cameras[0].reset();
  analyzer->cameras[1].reset();
  analyzer->tracker.reset();
  analyzer->have_time = false;
  analyzer->have_nearest = false;
  analyzer->nearest_disparities.clear();
}

ReldispStatus reldisp_analyzer_calibrate(ReldispAnalyzer *analyzer,
                                         double distance,
                                         ReldispCalibration *calibration) {
  if (!analyzer) return RELDISP_ERROR_INVALID_ARGUMENT;
  return guarded(analyzer,
                 [&] { return calibrate(analyzer, distance, calibration); });
}

ReldispStatus reldisp_analyzer_process_with_masks(
    ReldispAnalyzer *analyzer, const ReldispPlane *left,
    const ReldispPlane *right, int64_t timestamp_ns, uint8_t *left_mask,
    int left_mask_stride, uint8_t *right_mask, int right_mask_stride,
    ReldispResult *result) {
  // Both cameras at the stereo frame's timestamp.
  const ReldispCameraFrame l{left, -1, left_mask, left_mask_stride};
  const ReldispCameraFrame r{right, -1, right_mask, right_mask_stride};
  return reldisp_analyzer_process_cameras(analyzer, &l, &r, timestamp_ns,
                                          result);
}

ReldispStatus reldisp_analyzer_process_cameras(ReldispAnalyzer *analyzer,
                                               const ReldispCameraFrame *left,
                                               const ReldispCameraFrame *right,
                                               int64_t timestamp_ns,
                                               ReldispResult *result) {
  if (!analyzer) return RELDISP_ERROR_INVALID_ARGUMENT;
  if (!left || !right)
    return fail(analyzer, RELDISP_ERROR_INVALID_ARGUMENT,
                "a camera frame is NULL (pass one with plane NULL for no "
                "new frame)");
  const int64_t left_time =
      left->exposure_ns >= 0 ? left->exposure_ns : timestamp_ns;
  const int64_t right_time =
      right->exposure_ns >= 0 ? right->exposure_ns : timestamp_ns;
  // Without times, both are taken to expose together.
  const bool timed = left_time >= 0 && right_time >= 0;
  const int64_t exposures[2] = {timed ? left_time : 0, timed ? right_time : 0};
  ReldispStatus status;
  if (!result)
    status = fail(analyzer, RELDISP_ERROR_INVALID_ARGUMENT, "result is NULL");
  else if (exposures[1] - exposures[0] < -kMaxTimeOffsetNs ||
           exposures[1] - exposures[0] > kMaxTimeOffsetNs)
    status = fail(analyzer, RELDISP_ERROR_INVALID_ARGUMENT,
                  "the two frames' exposure times are more than 1 s apart");
  else
    status = guarded(analyzer, [&] {
      return process(analyzer, left->plane, right->plane, timestamp_ns,
                     exposures, left->mask, left->mask_stride, right->mask,
                     right->mask_stride, result);
    });
  // Refused or not, the caller may now let go of the frames it passed.
  return keep_replaced_frames(analyzer, left->plane, right->plane, status);
}

ReldispStatus reldisp_analyzer_set_frame_keeping(ReldispAnalyzer *analyzer,
                                                 ReldispFrameKeeping keeping) {
  if (!analyzer) return RELDISP_ERROR_INVALID_ARGUMENT;
  if (keeping != RELDISP_FRAMES_COPIED &&
      keeping != RELDISP_FRAMES_KEPT_BY_CALLER)
    return fail(analyzer, RELDISP_ERROR_INVALID_ARGUMENT,
                "unknown frame keeping " + std::to_string(keeping));
  analyzer->last_error.clear();
  if (keeping == analyzer->keeping) return RELDISP_OK;
  if (keeping == RELDISP_FRAMES_COPIED) {
    // The caller may let its frames go once this returns: only once they
    // are copied does the keeping change.
    const ReldispStatus status = guarded(analyzer, [&] {
      for (reldisp::CameraMotion &camera : analyzer->cameras)
        camera.own_reference();
      return RELDISP_OK;
    });
    if (status != RELDISP_OK) return status;
  }
  analyzer->keeping = keeping;
  return RELDISP_OK;
}

ReldispFrameKeeping reldisp_analyzer_get_frame_keeping(
    const ReldispAnalyzer *analyzer) {
  return analyzer ? analyzer->keeping : RELDISP_FRAMES_COPIED;
}

ReldispStatus reldisp_analyzer_process(ReldispAnalyzer *analyzer,
                                       const ReldispPlane *left,
                                       const ReldispPlane *right,
                                       int64_t timestamp_ns,
                                       ReldispResult *result) {
  return reldisp_analyzer_process_with_masks(
      analyzer, left, right, timestamp_ns, nullptr, 0, nullptr, 0, result);
}

const char *reldisp_analyzer_last_error(const ReldispAnalyzer *analyzer) {
  if (!analyzer) return "analyzer is NULL";
  return analyzer->last_error.c_str();
}

int reldisp_distance_from_disparity(const ReldispParams *params, int width,
                                    double disparity, double *relative_distance,
                                    double *distance) {
  const double inf = std::numeric_limits<double>::infinity();
  const double corrected =
      disparity + (params ? params->disparity_offset : 0.0);
  const double half_width = width * 0.5;
  const bool metric =
      params && (params->distance_scale > 0.0 ||
                 (params->baseline > 0.0 && params->hfov > 0.0));
  if (relative_distance)
    *relative_distance = corrected > 0.0 ? half_width / corrected : inf;
  if (distance) {
    *distance = 0.0;
    if (metric) {
      const double scale = metric_scale(*params, width);
      *distance = corrected > 0.0 ? scale / corrected : inf;
    }
  }
  return metric;
}

const char *reldisp_status_to_string(ReldispStatus status) {
  switch (status) {
    case RELDISP_OK:
      return "ok";
    case RELDISP_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RELDISP_ERROR_INVALID_FRAME:
      return "invalid frame";
    case RELDISP_ERROR_SIZE_MISMATCH:
      return "frame size mismatch";
    case RELDISP_ERROR_INVALID_PARAMS:
      return "invalid parameters";
    case RELDISP_ERROR_NO_MEMORY:
      return "out of memory";
    case RELDISP_ERROR_INTERNAL:
      return "internal error";
    case RELDISP_ERROR_NOT_READY:
      return "not ready";
  }
  return "unknown status";
}

const char *reldisp_frame_state_to_string(ReldispFrameState state) {
  switch (state) {
    case RELDISP_FRAME_ANALYSED:
      return "analysed";
    case RELDISP_FRAME_FIRST:
      return "first";
    case RELDISP_FRAME_RESET_SIZE:
      return "reset-size";
    case RELDISP_FRAME_RESET_TIME:
      return "reset-time";
    case RELDISP_FRAME_STALE:
      return "stale";
  }
  return "unknown";
}

}  // extern "C"
