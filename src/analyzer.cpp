// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The C API: validation, the stereo frame state machine and the conjugate
// pairs.  Every entry point catches what C++ may throw.

#include <cmath>
#include <cstddef>
#include <cstring>
#include <exception>
#include <limits>
#include <new>
#include <opencv2/core.hpp>
#include <string>

#include "camera-motion.hpp"
#include "reldisp-core.h"

struct _ReldispAnalyzer {
  ReldispParams params;
  reldisp::CameraMotion cameras[2];
  bool have_time = false;
  int64_t reference_time = 0;
  std::string last_error;
};

namespace {

constexpr double kPi = 3.14159265358979323846;

reldisp::MotionSettings motion_settings(const ReldispParams &p) {
  return {p.blur_sigma, p.threshold, p.noise_factor, p.min_pixels,
          p.border_margin};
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

void fill_object(const ReldispParams &p, int width,
                 const ReldispCameraMotion &left,
                 const ReldispCameraMotion &right, ReldispObject &object) {
  std::memset(&object, 0, sizeof(object));
  object.left = left;
  object.right = right;

  // The same object in both views (same rows), and a frame whose motion
  // means something (no global brightness change).
  const bool comparable =
      std::fabs(left.y0 - right.y0) <= p.vertical_tolerance &&
      std::fabs(left.y1 - right.y1) <= p.vertical_tolerance &&
      !left.brightness_change && !right.brightness_change;

  object.leftmost_disparity = left.x0 - right.x0;
  object.rightmost_disparity = left.x1 - right.x1;
  object.leftmost_valid =
      comparable && !left.left_at_border && !right.left_at_border;
  object.rightmost_valid =
      comparable && !left.right_at_border && !right.right_at_border;

  double offset_sum = 0.0;
  int offsets = 0;
  if (!left.top_at_border && !right.top_at_border) {
    offset_sum += left.y0 - right.y0;
    offsets++;
  }
  if (!left.bottom_at_border && !right.bottom_at_border) {
    offset_sum += left.y1 - right.y1;
    offsets++;
  }
  object.vertical_offset = offsets ? offset_sum / offsets : 0.0;

  double sum = 0.0;
  int pairs = 0;
  if (object.leftmost_valid) {
    sum += object.leftmost_disparity;
    pairs++;
  }
  if (object.rightmost_valid) {
    sum += object.rightmost_disparity;
    pairs++;
  }
  object.valid = pairs > 0;
  object.disparity = pairs ? sum / pairs : 0.0;

  object.has_distance =
      reldisp_distance_from_disparity(&p, width, object.disparity,
                                      &object.relative_distance,
                                      &object.distance);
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

ReldispStatus process(ReldispAnalyzer *a, const ReldispPlane *left,
                      const ReldispPlane *right, int64_t timestamp,
                      uint8_t *left_mask, int left_mask_stride,
                      uint8_t *right_mask, int right_mask_stride,
                      ReldispResult *result) {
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

  if (!have_references || size_changed || time_broken) {
    result->state = size_changed  ? RELDISP_FRAME_RESET_SIZE
                    : time_broken ? RELDISP_FRAME_RESET_TIME
                                  : RELDISP_FRAME_FIRST;
    for (int c = 0; c < 2; c++) {
      a->cameras[c].reset();
      a->cameras[c].store_reference(*frames[c]);
      clear_mask(masks[c], mask_strides[c], width, height);
    }
  } else {
    result->state = RELDISP_FRAME_ANALYSED;
    const reldisp::MotionSettings settings = motion_settings(a->params);
    for (int c = 0; c < 2; c++) {
      // Analysing also makes the frame the camera's next reference.
      a->cameras[c].analyse(*frames[c], settings, result->cameras[c], masks[c],
                            mask_strides[c]);
    }
    const ReldispCameraMotion &l = result->cameras[RELDISP_CAMERA_LEFT];
    const ReldispCameraMotion &r = result->cameras[RELDISP_CAMERA_RIGHT];
    if (l.motion && r.motion) {
      fill_object(a->params, width, l, r, result->objects[0]);
      result->n_objects = 1;
    }
  }
  a->have_time = timestamp >= 0;
  a->reference_time = timestamp;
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
  analyzer->have_time = false;
}

ReldispStatus reldisp_analyzer_process_with_masks(
    ReldispAnalyzer *analyzer, const ReldispPlane *left,
    const ReldispPlane *right, int64_t timestamp_ns, uint8_t *left_mask,
    int left_mask_stride, uint8_t *right_mask, int right_mask_stride,
    ReldispResult *result) {
  if (!analyzer) return RELDISP_ERROR_INVALID_ARGUMENT;
  if (!result)
    return fail(analyzer, RELDISP_ERROR_INVALID_ARGUMENT, "result is NULL");
  return guarded(analyzer, [&] {
    return process(analyzer, left, right, timestamp_ns, left_mask,
                   left_mask_stride, right_mask, right_mask_stride, result);
  });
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
  const bool metric = params && params->baseline > 0.0 && params->hfov > 0.0;
  if (relative_distance)
    *relative_distance = corrected > 0.0 ? half_width / corrected : inf;
  if (distance) {
    *distance = 0.0;
    if (metric) {
      const double focal = half_width / std::tan(params->hfov * kPi / 360.0);
      *distance = corrected > 0.0 ? focal * params->baseline / corrected : inf;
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
