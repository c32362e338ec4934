/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * reldisp core: relative disparity from motion in two uncalibrated cameras
 * (Searle & Green, "Relative Disparity Using Motion in Stereo Vision").
 *
 * A plain C API over a C++ implementation.  It knows nothing of GStreamer:
 * frames go in as luma planes, results come out as plain structs.  No
 * exception crosses this boundary and there is no global state, so any
 * number of analyzers may run in one process (one thread per analyzer at a
 * time).
 */

#ifndef RELDISP_CORE_H
#define RELDISP_CORE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(RELDISP_CORE_COMPILATION) && defined(__GNUC__)
#define RELDISP_CORE_API __attribute__ ((visibility ("default")))
#else
#define RELDISP_CORE_API
#endif

/* The largest frame side the analyzer accepts; anything larger is refused as
 * absurd rather than risking an allocation failure half-way through. */
#define RELDISP_MAX_FRAME_SIDE 16384

/* The most objects reported per frame (see ReldispParams.max_objects). */
#define RELDISP_MAX_OBJECTS 16

/* The most separate moving regions measured per camera and frame; beyond it
 * the largest are kept. */
#define RELDISP_MAX_REGIONS 16

typedef enum
{
  RELDISP_OK = 0,
  RELDISP_ERROR_INVALID_ARGUMENT,
  RELDISP_ERROR_INVALID_FRAME,
  RELDISP_ERROR_SIZE_MISMATCH,
  RELDISP_ERROR_INVALID_PARAMS,
  RELDISP_ERROR_NO_MEMORY,
  RELDISP_ERROR_INTERNAL,
  /* The call needs something the analyzer has not seen yet (calibrating
   * with no object in view). */
  RELDISP_ERROR_NOT_READY
} ReldispStatus;

typedef enum
{
  RELDISP_CAMERA_LEFT = 0,
  RELDISP_CAMERA_RIGHT = 1
} ReldispCamera;

/* What happened to a stereo frame. */
typedef enum
{
  /* Both cameras were differenced against their previous frame. */
  RELDISP_FRAME_ANALYSED = 0,
  /* No previous frame yet (first frame, or after reldisp_analyzer_reset()):
   * stored as the reference, nothing measured. */
  RELDISP_FRAME_FIRST,
  /* The frame size changed: the motion state was reset. */
  RELDISP_FRAME_RESET_SIZE,
  /* The timestamp went backwards or jumped by more than max_frame_gap_ns:
   * differencing across the gap would be meaningless, the state was reset. */
  RELDISP_FRAME_RESET_TIME,
  /* One camera had no new frame (it is slower, or dropped one).  Neither
   * camera's reference is advanced, so when both are fresh again the two
   * differences span the same time interval. */
  RELDISP_FRAME_STALE
} ReldispFrameState;

typedef struct
{
  const uint8_t *data;
  int width;
  int height;
  int stride;                   /* bytes from one row to the next, >= width */
} ReldispPlane;

typedef struct
{
  /* Gaussian filter sigma in pixels applied to |Y(t) - Y(t-1)|; 0 = none. */
  double blur_sigma;
  /* Fixed threshold in grey levels on the filtered difference; 0 = automatic
   * from the estimated sensor noise. */
  int threshold;
  /* Automatic threshold: this many noise standard deviations above the
   * noise mean of the filtered difference. */
  double noise_factor;
  /* A column (row) counts as moving only with at least this many moving
   * pixels, so a single noise pixel cannot move an extremity. */
  int min_pixels;
  /* An extremity this close (px) to the frame edge is "at the border": the
   * object probably continues outside the view, the pair is not used. */
  int border_margin;
  /* The two cameras' top and bottom extremities must agree within this many
   * pixels (after nothing else), or the motion is not the same object. */
  double vertical_tolerance;
  /* Camera separation in metres; 0 = unknown (no metric distance). */
  double baseline;
  /* Horizontal field of view in degrees; 0 = unknown (no metric distance). */
  double hfov;
  /* Added to every disparity (px); corrects slightly convergent cameras. */
  double disparity_offset;
  /* A larger jump between consecutive timestamps resets the motion state. */
  int64_t max_frame_gap_ns;

  /* Several objects: a moving region needs at least min_area moving pixels
   * (smaller specks are dropped); regions closer than merge_distance px are
   * one region (the parts of one mover); at most max_objects objects
   * (1..RELDISP_MAX_OBJECTS) are reported, nearest first. */
  int min_area;
  int merge_distance;
  int max_objects;
  /* Boolean, default on.  Off = the paper's method: all of a camera's motion
   * is one object, its extremities the whole picture's. */
  int separate_objects;
  /* A pair of regions is one object only when the left-most disparity lies
   * within [min_disparity, max_disparity] px after disparity_offset;
   * max_disparity 0 = half the frame width. */
  double min_disparity;
  double max_disparity;
  /* The left camera's picture lies this many px lower than the right's
   * (left minus right); matching and the vertical checks allow for it.
   * With estimate_vertical_offset, only until the offset is estimated. */
  double vertical_offset;
  /* f * B in px * metres, so that distance = distance_scale / (disparity +
   * disparity_offset); 0 = from baseline and hfov.  Set by calibration. */
  double distance_scale;
  /* Temporal smoothing of each object's disparity, a One-Euro filter timed
   * by the timestamps: its time constant at rest in seconds (0 = off), and
   * how fast it opens up with speed (its beta, per px/s). */
  double smoothing;
  double smoothing_beta;
  /* Free-running cameras: the right camera exposes this many ns later than
   * its timestamp says, relative to the left one (within +-1 s).  Each
   * object's right-camera extremities are brought to the left camera's
   * instant by the object's image speed before disparities are taken, so
   * that lateral motion does not read as depth. */
  int64_t time_offset_ns;
  /* Boolean, default on: once the offset has been estimated from the data
   * (ReldispAlignment.time_offset_known) and differs from zero beyond its
   * uncertainty, that estimate is used instead of time_offset_ns.  Off,
   * time_offset_ns is used as it is (set or locked by the user). */
  int estimate_time_offset;
  /* Radial lens distortion (Brown-Conrady, in image coordinates normalised
   * by the focal length from hfov, about the picture's centre; negative k1
   * is barrel).  Taken out of the extremity coordinates (and so out of the
   * region boxes in ReldispResult), not out of the picture.  Non-zero values
   * need hfov. */
  double k1;
  double k2;
  /* An object measured with less confidence than this (0..1) is reported
   * but not valid: its pairs are not used (0 = every object). */
  double min_confidence;
  /* Boolean, default on: once the cameras' vertical offset has been
   * estimated from the objects (ReldispAlignment.vertical_offset_known),
   * the estimate is used instead of vertical_offset, so that cameras at
   * slightly different heights need no setting.  Off, vertical_offset is
   * used as it is (set or locked by the user). */
  int estimate_vertical_offset;
  /* An object measured before and not this frame (it stopped, or its pairs
   * were refused) is held: reported, not valid, with its last measurement
   * (ReldispObject.held), for at most this long (s, up to 2.5, as long as
   * an unseen track is kept; 0 = never), while it
   * was at rest, its depth steady, and no valid object covers it. */
  double hold_time;
} ReldispParams;

typedef struct
{
  int motion;                   /* boolean: this camera saw motion */
  /* Box of the motion in sub-pixel coordinates: pixel column i spans
   * [i, i + 1), so a region covering columns 10..20 has x0 = 10, x1 = 21. */
  double x0, y0, x1, y1;
  /* Counted for regions under 96 px either way and whenever masks are
   * asked for; for larger ones counted along the edges and estimated inside
   * (docs/core.md). */
  uint32_t moving_pixels;
  /* Booleans: the extremity there is not the mover's own end: it lies
   * within border_margin px of that edge of the picture, or (the
   * *_divided ones) where the motion was divided from another mover it
   * touched, a tape passing it or a person beside it (docs/how-it-works.md,
   * step 6). */
  int left_at_border;
  int right_at_border;
  int top_at_border;
  int bottom_at_border;
  int left_divided;
  int right_divided;
  /* Threshold used on the filtered difference, and the estimated standard
   * deviation of the temporal difference noise (grey levels). */
  double threshold;
  double noise_sigma;
  /* Global brightness: the gain from the previous frame to this one
   * (auto-exposure, flicker), compensated before differencing; the median
   * signed difference left after compensation (grey levels); and whether
   * the change was too large to compensate (a gain beyond 4 %, or a shift of
   * 1.5 levels): then no pair of this frame is used. */
  double brightness_gain;
  double brightness_shift;
  int brightness_change;
} ReldispCameraMotion;

/* One separate moving region of one camera's picture. */
typedef struct
{
  double x0, y0, x1, y1;        /* as in ReldispCameraMotion */
  uint32_t moving_pixels;
  int left_at_border;
  int right_at_border;
  int top_at_border;
  int bottom_at_border;
  int left_divided;
  int right_divided;
  /* Index in ReldispResult.objects of the object it belongs to (one object
   * may have several neighbouring regions, the pieces of one mover, and a
   * region may hold a nearer mover found at its own depth as well); -1 when
   * no region of the other camera matched it (it is not paired by force)
   * and it holds no such mover, or its object is beyond max_objects. */
  int object;
} ReldispRegion;

typedef struct
{
  /* Stable while the object is tracked from frame to frame: 1, 2, ... */
  uint32_t id;
  /* Frames this id has been seen in, this one included. */
  uint32_t age;
  int valid;                    /* boolean: at least one conjugate pair is valid */
  /* The mean of the valid pairs, px; smoothed over time when
   * ReldispParams.smoothing is set, raw_disparity otherwise. */
  double disparity;
  double raw_disparity;         /* this frame's mean of the valid pairs, px */
  int smoothed;                 /* boolean: disparity went through the filter */
  /* How sure the measurement is, 0..1 (0 when not valid): how well the two
   * regions agree as one thing (rows, widths, the pictures), times how well
   * its extremity pairs agree with each other or with the pictures at each
   * extremity (0.5 where nothing could be compared), times 0.7 when only
   * one pair is valid. */
  double confidence;
  int leftmost_valid;
  int rightmost_valid;
  /* Left camera x0 - right camera x0 (px); where the pictures at the
   * extremity confirm the pair, the mean of that and where the pictures
   * fit best (between the pixels), and for cameras exposed apart brought
   * to one instant. */
  double leftmost_disparity;
  double rightmost_disparity;   /* likewise, x1 - x1 */
  /* (W/2) / (disparity + disparity_offset) = Z * tan(HFOV/2) / baseline:
   * proportional to the distance.  +inf when the corrected disparity is not
   * positive. */
  double relative_distance;
  int has_distance;             /* boolean: baseline and hfov were given */
  double distance;              /* metres, when has_distance */
  /* Left camera minus right camera, from the top and bottom extremity
   * differences that are not at a border (px): their mean, or where they
   * differ by more than 2 px the one nearer ReldispParams.vertical_offset
   * (or its estimate). */
  double vertical_offset;
  /* The object's region in each camera (boxes, borders, moving pixels; the
   * camera-wide fields as in ReldispResult.cameras).  With one valid pair
   * the boxes reach from its extremity only as far as the pictures show
   * movers at its depth (another mover the region holds cut off). */
  ReldispCameraMotion left;
  ReldispCameraMotion right;
  /* Its first region in ReldispResult.regions[LEFT] and [RIGHT]; an object
   * found inside a left region that no right region matched (a nearer
   * mover the pictures show at its own depth) has right_region -1. */
  int left_region;
  int right_region;
  /* Frames since the object was last measured (0: valid, or never
   * measured).  A held object (held > 0, ReldispParams.hold_time) is not
   * valid; its disparity, relative_distance and distance are its last
   * measurement's, and so are its boxes where none of its motion was seen
   * this frame; raw_disparity and confidence are 0. */
  uint32_t held;
} ReldispObject;

/* Running estimates of how the two cameras are mounted, from the objects
 * measured so far, so that a user can straighten them. */
typedef struct
{
  /* The left picture lies this many px lower than the right one: the
   * median of the last 64 top and bottom edges' offsets of matched objects
   * whose boxes are clear of the borders and equally tall in both views (a
   * region merged differently in the two views is neither); while there
   * are fewer than 8 of those, of the other edges of objects cut by the
   * same border in both views that lie within vertical_tolerance of
   * vertical_offset.  Known after 8 samples. */
  int vertical_offset_known;
  double vertical_offset;
  uint32_t vertical_offset_samples;
  /* The disparity of the farthest movers seen: the 5th percentile of the
   * last 256 valid objects' disparities, known after 60.  A point at
   * infinity shows at most this, so a negative value means the cameras toe
   * in by at least that much (-far_disparity is then the least
   * disparity_offset that makes every mover's distance finite); with far
   * movers (a street, a hall) it approaches the toe-in itself. */
  int far_known;
  double far_disparity;
  uint32_t far_samples;
  /* How much later the right camera exposes than its timestamps say, ns:
   * lateral motion adds a disparity of (image speed) x (offset), so the
   * offset is the slope of the disparity against the speed within each
   * object (regressed over the last 300 samples of objects moving sideways
   * both ways).  Known once the speeds vary enough and it is within
   * 1.5 ms. */
  int time_offset_known;
  int64_t time_offset_estimate_ns;
  uint32_t time_offset_samples;
  /* The vertical offset this frame was matched with (px): vertical_offset,
   * or with estimate_vertical_offset the estimate once it is known. */
  double vertical_offset_used;
} ReldispAlignment;

typedef struct
{
  int64_t timestamp_ns;
  ReldispFrameState state;
  int width;
  int height;
  /* Whole-frame motion per camera, indexed by ReldispCamera. */
  ReldispCameraMotion cameras[2];
  /* Objects seen by both cameras; nearest valid first. */
  uint32_t n_objects;
  ReldispObject objects[RELDISP_MAX_OBJECTS];
  /* Each camera's moving regions, left to right, matched or not. */
  uint32_t n_regions[2];
  ReldispRegion regions[2][RELDISP_MAX_REGIONS];
  ReldispAlignment alignment;
  /* The right camera's exposure minus the left camera's, ns, as used to
   * bring their extremities to one instant (timestamps and time offset). */
  int64_t skew_ns;
} ReldispResult;

/* What a calibration solved (see reldisp_analyzer_calibrate()). */
typedef struct
{
  double distance;              /* metres, as given */
  double disparity;             /* the nearest object's disparity it used (its
                                 * median over the last 15 frames) */
  int solved_scale;             /* boolean: distance_scale was solved */
  int solved_offset;            /* boolean: disparity_offset was solved */
  double distance_scale;        /* the analyzer's values now */
  double disparity_offset;
  uint32_t points;              /* calibration distances used, 1 or 2 */
} ReldispCalibration;

typedef struct _ReldispAnalyzer ReldispAnalyzer;

RELDISP_CORE_API void reldisp_params_init_defaults (ReldispParams * params);

/* Returns RELDISP_OK or RELDISP_ERROR_INVALID_PARAMS; when message is not
 * NULL it receives a static text naming the offending field. */
RELDISP_CORE_API ReldispStatus reldisp_params_validate (const ReldispParams *
    params, const char **message);

/* params may be NULL for the defaults.  Returns NULL on invalid params or
 * out of memory; the reason goes to *error_message when that is not NULL
 * (a static string). */
RELDISP_CORE_API ReldispAnalyzer *reldisp_analyzer_new (const ReldispParams *
    params, const char **error_message);

RELDISP_CORE_API void reldisp_analyzer_free (ReldispAnalyzer * analyzer);

/* Takes effect from the next frame; the motion state is kept. */
RELDISP_CORE_API ReldispStatus reldisp_analyzer_set_params (ReldispAnalyzer *
    analyzer, const ReldispParams * params);

RELDISP_CORE_API void reldisp_analyzer_get_params (const ReldispAnalyzer *
    analyzer, ReldispParams * params);

/* Forget the previous frames (after a flush or seek). */
RELDISP_CORE_API void reldisp_analyzer_reset (ReldispAnalyzer * analyzer);

/* Where the analyzer finds each camera's previous frame. */
typedef enum
{
  /* The analyzer copies every frame it takes (the default): the caller may
   * reuse a frame's memory as soon as the call returns. */
  RELDISP_FRAMES_COPIED = 0,
  /* The caller keeps the last frame it passed for each camera readable and
   * unchanged until it passes that camera's next frame (or resets or frees
   * the analyzer); the analyzer reads it there and copies nothing, which
   * saves a third of the memory traffic of a frame.  Where a frame passed
   * does not become the reference (a stale stereo frame, an error), the
   * analyzer copies the one it replaces before returning. */
  RELDISP_FRAMES_KEPT_BY_CALLER
} ReldispFrameKeeping;

/* Takes effect from the next frame.  Back to RELDISP_FRAMES_COPIED, the
 * frames held are copied at once; if that fails (RELDISP_ERROR_NO_MEMORY)
 * the keeping stays RELDISP_FRAMES_KEPT_BY_CALLER. */
RELDISP_CORE_API ReldispStatus reldisp_analyzer_set_frame_keeping
    (ReldispAnalyzer * analyzer, ReldispFrameKeeping keeping);

RELDISP_CORE_API ReldispFrameKeeping reldisp_analyzer_get_frame_keeping (const
    ReldispAnalyzer * analyzer);

/* One camera's frame for reldisp_analyzer_process_cameras(). */
typedef struct
{
  const ReldispPlane *plane;    /* NULL: no new frame from this camera */
  /* When it was exposed, ns on the same clock as the other camera's
   * (running time); -1 = at the stereo frame's timestamp. */
  int64_t exposure_ns;
  uint8_t *mask;                /* may be NULL, as in _process_with_masks() */
  int mask_stride;
} ReldispCameraFrame;

/* As reldisp_analyzer_process_with_masks(), for cameras that are not
 * synchronised: each frame with its own exposure time (free-running
 * webcams, cameras at different rates).  timestamp_ns is the stereo
 * frame's time, by which frames are differenced and objects tracked. */
RELDISP_CORE_API ReldispStatus reldisp_analyzer_process_cameras
    (ReldispAnalyzer * analyzer, const ReldispCameraFrame * left,
    const ReldispCameraFrame * right, int64_t timestamp_ns,
    ReldispResult * result);

/* Analyse one stereo frame.  A camera with no new frame since the last call
 * is passed as NULL (see RELDISP_FRAME_STALE).  On error *result is filled
 * with an empty result and reldisp_analyzer_last_error() says why. */
RELDISP_CORE_API ReldispStatus reldisp_analyzer_process (ReldispAnalyzer *
    analyzer, const ReldispPlane * left, const ReldispPlane * right,
    int64_t timestamp_ns, ReldispResult * result);

/* As reldisp_analyzer_process(), and also writes each camera's motion mask
 * (255 moving, 0 still) into the given planes of the same size (either may
 * be NULL).  Masks are all 0 when nothing was differenced, and untouched
 * when neither camera had a frame (their size is not known then). */
RELDISP_CORE_API ReldispStatus reldisp_analyzer_process_with_masks
    (ReldispAnalyzer * analyzer, const ReldispPlane * left,
    const ReldispPlane * right, int64_t timestamp_ns, uint8_t * left_mask,
    int left_mask_stride, uint8_t * right_mask, int right_mask_stride,
    ReldispResult * result);

/* One-point calibration: the nearest valid object of the last analysed
 * frame is at distance metres (its median disparity over the last half
 * second, 15 frames, is used).  With baseline and hfov unknown (and no
 * distance_scale yet) it solves distance_scale; with them known, it solves
 * disparity_offset; after an earlier call at a clearly different distance
 * (10 % or more) it solves both from the two points.  The solved values
 * become the analyzer's parameters (reldisp_analyzer_get_params()) and go
 * to *calibration.  RELDISP_ERROR_NOT_READY when there is no valid object,
 * RELDISP_ERROR_INVALID_ARGUMENT for a distance that is not positive or a
 * solution that is not (the points contradict each other). */
RELDISP_CORE_API ReldispStatus reldisp_analyzer_calibrate (ReldispAnalyzer *
    analyzer, double distance, ReldispCalibration * calibration);

/* The message of the last failed call on this analyzer ("" after success). */
RELDISP_CORE_API const char *reldisp_analyzer_last_error (const
    ReldispAnalyzer * analyzer);

/* The relative and metric distances of a disparity (px) in a frame of the
 * given width, as the analyzer computes them.  Returns whether the metric
 * distance is known (distance_scale, or baseline and hfov, set); values are
 * +inf when the corrected disparity is not positive. */
RELDISP_CORE_API int reldisp_distance_from_disparity (const ReldispParams *
    params, int width, double disparity, double *relative_distance,
    double *distance);

RELDISP_CORE_API const char *reldisp_status_to_string (ReldispStatus status);

RELDISP_CORE_API const char *reldisp_frame_state_to_string (ReldispFrameState
    state);

#ifdef __cplusplus
}
#endif

#endif /* RELDISP_CORE_H */
