/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * reldisp: relative disparity from motion in two uncalibrated cameras.
 */

/**
 * SECTION:element-reldisp
 * @title: reldisp
 *
 * Measures how near a moving object is from two ordinary, uncalibrated
 * cameras, with the method of Searle & Green, "Relative Disparity Using
 * Motion in Stereo Vision": in each camera the absolute difference of
 * consecutive frames is Gaussian-filtered and thresholded; the left-most
 * moving points of the two cameras form a conjugate pair, likewise the
 * right-most, and their horizontal difference is the relative disparity
 * (larger = nearer).  With #GstRelDisp:baseline and #GstRelDisp:hfov it is
 * turned into a distance in metres.
 *
 * The element has two Always sink pads, `sink_left` and `sink_right`, whose
 * buffers are paired by running time.  When one camera is slower, the
 * aggregator repeats its last buffer; a repeat is never differenced against
 * itself: that frame reports `state` "stale" and valid = FALSE, and neither
 * camera's reference frame advances, so that the next difference spans the
 * same interval in both cameras.
 *
 * The output is the annotated picture (#GstRelDisp:output), with a
 * #GstRelDispMeta (from `<gst/reldisp/reldisp.h>`, pkg-config
 * `gstreamer-reldisp-1.0`), a #GstCustomMeta named "GstRelDispCustomMeta"
 * holding the message structure (for Python), and one
 * #GstVideoRegionOfInterestMeta per camera that saw motion (types
 * "reldisp-left" and "reldisp-right", in output-frame coordinates).
 *
 * ## Element messages
 *
 * With #GstRelDisp:post-messages, an element message named "reldisp" is
 * posted for each output frame (or each #GstRelDisp:message-interval):
 *
 * - `timestamp`, `stream-time`, `running-time`, `duration` (guint64): of the
 *   output buffer (of the first one and of the whole interval when
 *   summarising)
 * - `valid` (gboolean): at least one conjugate pair was measured
 * - `disparity` (gdouble): mean of the valid pairs, camera pixels
 * - `leftmost-valid`, `rightmost-valid` (gboolean)
 * - `leftmost-disparity`, `rightmost-disparity` (gdouble): left camera's
 *   extremity minus the right camera's; where the pictures at the extremity
 *   confirm the pair, the mean with where they fit best, to a fraction of a
 *   pixel
 * - `relative-distance` (gdouble): (W/2) / (disparity + disparity-offset) =
 *   Z tan(HFOV/2) / baseline, proportional to the distance
 * - `distance` (gdouble, metres): only when baseline and hfov are both set
 * - `left-box`, `right-box` (GstValueArray of 4 gdouble: x0, y0, x1, y1 in
 *   that camera's pixels): only when that camera saw motion
 * - `vertical-offset` (gdouble): left minus right top/bottom extremities
 * - `left-motion`, `right-motion` (gboolean): each camera saw motion
 * - `brightness-change` (gboolean): a camera's whole picture changed
 *   brightness by more than 4 % (auto-exposure): nothing is measured on
 *   that frame
 * - `left-brightness-gain`, `right-brightness-gain` (gdouble): each
 *   camera's brightness against its previous frame (1 = unchanged; 0 when
 *   nothing was differenced), compensated before differencing
 * - `state` (string): "analysed", "first", "stale", "reset-size",
 *   "reset-time" or, for a summary, "summary"
 * - `id` (guint): the nearest object's id (0 when none); `raw-disparity`
 *   (gdouble): its disparity before #GstRelDisp:smoothing; `confidence`
 *   (gdouble, 0..1): how sure its measurement is
 * - `objects` (GstValueList of GstStructure "object"): every object seen by
 *   both cameras, nearest valid first, each with `id`, `age`, `valid`,
 *   `disparity`, `raw-disparity`, `confidence`, the extremity fields,
 *   `relative-distance`, `distance` (when known), `vertical-offset`,
 *   `held`, `left-box` and `right-box`
 * - `held` (guint): frames since the object was last measured, 0 when it
 *   is measured in this frame: a held object (#GstRelDisp:hold-time) is
 *   not valid, and its `disparity` and `distance` are its last
 *   measurement's
 * - `left-unmatched`, `right-unmatched` (guint): moving regions of one
 *   camera that nothing in the other matched
 * - `vertical-offset-estimate`, `far-disparity` (gdouble): running
 *   estimates of the cameras' alignment, once known (the vertical offset;
 *   the disparity of the farthest movers, negative for toed-in cameras)
 * - `vertical-offset-used` (gdouble): the vertical offset the frame was
 *   matched with: #GstRelDisp:vertical-offset, or the estimate once known
 *   with #GstRelDisp:estimate-vertical-offset (analysed frames only)
 *
 * The top-level measurement fields describe the nearest valid object.
 * With #GstRelDisp:separate-objects off, all of a camera's motion is one
 * object, as in the paper.  The #GstRelDisp::calibrate action signal turns
 * a known distance into #GstRelDisp:distance-scale or
 * #GstRelDisp:disparity-offset and posts a "reldisp-calibrated" message.
 *
 * A summary (#GstRelDisp:message-interval > 0) also has `frames` and
 * `valid-frames` (guint); its disparities are the means over the frames of
 * the interval where that value was valid, its distances are computed from
 * the mean disparity, and its boxes are the last ones seen.
 *
 * ## Example launch lines
 * |[
 * gst-launch-1.0 videotestsrc pattern=ball ! video/x-raw,width=648,height=480 ! tee name=t \
 *   t. ! queue ! videocrop right=8 ! r.sink_left \
 *   t. ! queue ! videocrop left=8 ! r.sink_right \
 *   reldisp name=r ! videoconvert ! autovideosink
 * ]| One moving ball seen by two virtual cameras whose views are 8 pixels
 * apart: the annotation shows a disparity of 8 px.
 * |[
 * gst-launch-1.0 -m videotestsrc pattern=ball num-buffers=100 ! video/x-raw,width=648,height=480 ! tee name=t \
 *   t. ! queue ! videocrop right=8 ! r.sink_left \
 *   t. ! queue ! videocrop left=8 ! r.sink_right \
 *   reldisp name=r baseline=0.08 hfov=60 output=left ! fakesink
 * ]| The same with the bus messages printed, a distance in metres, and only
 * the left view.
 * |[
 * gst-launch-1.0 v4l2src device=/dev/video0 ! video/x-raw,width=640,height=480,framerate=30/1 ! r.sink_left \
 *   v4l2src device=/dev/video2 ! video/x-raw,width=640,height=480,framerate=30/1 ! r.sink_right \
 *   reldisp name=r baseline=0.08 hfov=60 ! videoconvert ! autovideosink
 * ]| Two USB cameras 8 cm apart, side by side in a window.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <string.h>

#include <gst/reldisp/reldisp.h>

#include "gstreldisp-private.h"

GST_DEBUG_CATEGORY (gst_reldisp_debug);
#define GST_CAT_DEFAULT gst_reldisp_debug

/* The core's parameters take the core's defaults
 * (reldisp_params_init_defaults); these are the element's own. */
#define DEFAULT_OUTPUT GST_RELDISP_OUTPUT_SIDE_BY_SIDE
#define DEFAULT_ANNOTATE TRUE
#define DEFAULT_POST_MESSAGES TRUE
#define DEFAULT_MESSAGE_INTERVAL 0

enum
{
  PROP_0,
  /* The core's parameters, in the order of core_properties[]. */
  PROP_THRESHOLD,
  PROP_BLUR_SIGMA,
  PROP_MIN_PIXELS,
  PROP_BORDER_MARGIN,
  PROP_VERTICAL_TOLERANCE,
  PROP_NOISE_FACTOR,
  PROP_BASELINE,
  PROP_HFOV,
  PROP_DISPARITY_OFFSET,
  PROP_SEPARATE_OBJECTS,
  PROP_MAX_OBJECTS,
  PROP_MIN_AREA,
  PROP_MERGE_DISTANCE,
  PROP_MIN_DISPARITY,
  PROP_MAX_DISPARITY,
  PROP_VERTICAL_OFFSET,
  PROP_ESTIMATE_VERTICAL_OFFSET,
  PROP_DISTANCE_SCALE,
  PROP_SMOOTHING,
  PROP_SMOOTHING_BETA,
  PROP_TIME_OFFSET,
  PROP_ESTIMATE_TIME_OFFSET,
  PROP_K1,
  PROP_K2,
  PROP_MIN_CONFIDENCE,
  PROP_HOLD_TIME,
  PROP_LAST_CORE = PROP_HOLD_TIME,
  /* The element's own. */
  PROP_OUTPUT,
  PROP_ANNOTATE,
  PROP_POST_MESSAGES,
  PROP_MESSAGE_INTERVAL,
};

/* A property that is a field of ReldispParams: its type (G_TYPE_INT,
 * G_TYPE_UINT and G_TYPE_BOOLEAN are int fields, G_TYPE_DOUBLE a double
 * one, G_TYPE_INT64 an int64_t one), its range and whether it can be
 * controlled.  The default is the
 * core's; a test checks every range against the core's own check. */
typedef struct
{
  guint id;
  const gchar *name;
  const gchar *nick;
  const gchar *blurb;
  GType type;
  gsize offset;
  gdouble minimum;
  gdouble maximum;
  gboolean controllable;
} CoreProperty;

#define FIELD(f) G_STRUCT_OFFSET (ReldispParams, f)
#define SIDE ((gdouble) RELDISP_MAX_FRAME_SIDE)

static const CoreProperty core_properties[] = {
  /**
   * GstRelDisp:threshold:
   *
   * Threshold on the filtered frame difference, in grey levels; 0 chooses
   * it automatically from the estimated sensor noise of each camera.
   */
  {PROP_THRESHOLD, "threshold", "Threshold",
        "Motion threshold on the filtered frame difference, in grey levels "
        "(0 = automatic from each camera's noise)", G_TYPE_INT,
      FIELD (threshold), 0, 255, TRUE},
  /**
   * GstRelDisp:blur-sigma:
   *
   * Sigma of the Gaussian filter applied to the frame difference.
   */
  {PROP_BLUR_SIGMA, "blur-sigma", "Blur sigma",
        "Sigma in pixels of the Gaussian filter on the frame difference "
        "(0 = no filter)", G_TYPE_DOUBLE, FIELD (blur_sigma), 0.0, 20.0,
      TRUE},
  /**
   * GstRelDisp:min-pixels:
   *
   * A column (row) counts as moving only when it holds at least this many
   * moving pixels, so one noise pixel cannot move an extremity.
   */
  {PROP_MIN_PIXELS, "min-pixels", "Minimum pixels",
        "Moving pixels a column or row needs to count as moving (pixels)",
      G_TYPE_UINT, FIELD (min_pixels), 1, SIDE, TRUE},
  /**
   * GstRelDisp:border-margin:
   *
   * An extremity this close to the frame edge is not used: the object
   * probably continues outside the view.
   */
  {PROP_BORDER_MARGIN, "border-margin", "Border margin",
      "Extremities within this many pixels of the frame edge are not used "
        "(pixels)", G_TYPE_UINT, FIELD (border_margin), 0, SIDE, TRUE},
  /**
   * GstRelDisp:vertical-tolerance:
   *
   * How far apart (px) the two cameras' top and bottom extremities may be
   * for the motion to count as the same object.
   */
  {PROP_VERTICAL_TOLERANCE, "vertical-tolerance", "Vertical tolerance",
        "Largest difference in pixels between the cameras' top and bottom "
        "extremities of one object", G_TYPE_DOUBLE,
      FIELD (vertical_tolerance), 0.0, SIDE, TRUE},
  /**
   * GstRelDisp:noise-factor:
   *
   * With the automatic threshold: how many noise deviations above the noise
   * mean the threshold lies.
   */
  {PROP_NOISE_FACTOR, "noise-factor", "Noise factor",
        "Automatic threshold: how many standard deviations of the noise "
        "above its mean", G_TYPE_DOUBLE, FIELD (noise_factor), 0.5, 100.0,
      TRUE},
  /**
   * GstRelDisp:baseline:
   *
   * Distance between the two cameras in metres; with #GstRelDisp:hfov it
   * gives the distance in metres.
   */
  {PROP_BASELINE, "baseline", "Baseline",
        "Distance between the cameras in metres (0 = unknown)", G_TYPE_DOUBLE,
      FIELD (baseline), 0.0, 1000.0, TRUE},
  /**
   * GstRelDisp:hfov:
   *
   * Horizontal field of view of the cameras in degrees.
   */
  {PROP_HFOV, "hfov", "Horizontal field of view",
        "Horizontal field of view of the cameras in degrees (0 = unknown)",
      G_TYPE_DOUBLE, FIELD (hfov), 0.0, 179.0, TRUE},
  /**
   * GstRelDisp:disparity-offset:
   *
   * Added to every disparity: corrects slightly convergent (toed-in)
   * cameras, which shift every disparity by a constant.
   */
  {PROP_DISPARITY_OFFSET, "disparity-offset", "Disparity offset",
        "Pixels added to every disparity to correct convergent cameras",
      G_TYPE_DOUBLE, FIELD (disparity_offset), -SIDE, SIDE, TRUE},
  /**
   * GstRelDisp:separate-objects:
   *
   * Split each camera's motion into separate moving regions, pair them
   * across the cameras and follow each object.  Off, all of a camera's
   * motion is one object, as in the paper.
   */
  {PROP_SEPARATE_OBJECTS, "separate-objects", "Separate objects",
        "Measure each moving object on its own (off: all of a camera's "
        "motion is one object, as in the paper)", G_TYPE_BOOLEAN,
      FIELD (separate_objects), 0, 1, FALSE},
  /**
   * GstRelDisp:max-objects:
   *
   * The most objects reported per frame, nearest first.
   */
  {PROP_MAX_OBJECTS, "max-objects", "Maximum objects",
        "The most objects reported per frame (objects), nearest first",
      G_TYPE_UINT, FIELD (max_objects), 1, RELDISP_MAX_OBJECTS, FALSE},
  /**
   * GstRelDisp:min-area:
   *
   * A moving region needs at least this many moving pixels; smaller specks
   * (noise, a leaf) are dropped.  For regions of 96 px and more both ways
   * the count is partly estimated (docs/core.md).
   */
  {PROP_MIN_AREA, "min-area", "Minimum area",
        "Moving pixels a region needs to count as an object (pixels)",
      G_TYPE_UINT, FIELD (min_area), 1, 1 << 24, TRUE},
  /**
   * GstRelDisp:merge-distance:
   *
   * Moving regions closer than this many pixels are one region (the parts
   * of one mover).
   */
  {PROP_MERGE_DISTANCE, "merge-distance", "Merge distance",
        "Moving regions closer than this many pixels are joined into one",
      G_TYPE_UINT, FIELD (merge_distance), 0, 256, TRUE},
  /**
   * GstRelDisp:min-disparity:
   *
   * Two regions are paired only when their disparity (with
   * #GstRelDisp:disparity-offset) is at least this; negative values allow
   * for toed-in cameras.
   */
  {PROP_MIN_DISPARITY, "min-disparity", "Minimum disparity",
        "Smallest disparity in pixels a pair of regions may have",
      G_TYPE_DOUBLE, FIELD (min_disparity), -SIDE, SIDE, TRUE},
  /**
   * GstRelDisp:max-disparity:
   *
   * Two regions are paired only when their disparity is at most this
   * (0 = half the frame width).
   */
  {PROP_MAX_DISPARITY, "max-disparity", "Maximum disparity",
        "Largest disparity in pixels a pair of regions may have "
        "(0 = half the frame width)", G_TYPE_DOUBLE, FIELD (max_disparity),
      0.0, SIDE, TRUE},
  /**
   * GstRelDisp:vertical-offset:
   *
   * How many pixels lower the left picture lies than the right one
   * (misaligned cameras); pairing and the vertical checks allow for it.
   * With #GstRelDisp:estimate-vertical-offset, only until the offset has
   * been estimated (the messages' `vertical-offset-estimate`).
   */
  {PROP_VERTICAL_OFFSET, "vertical-offset", "Vertical offset",
        "Pixels the left picture lies lower than the right one (see the "
        "messages' vertical-offset-estimate)", G_TYPE_DOUBLE,
      FIELD (vertical_offset), -SIDE, SIDE, TRUE},
  /**
   * GstRelDisp:estimate-vertical-offset:
   *
   * Estimate how much lower the left picture lies from the objects' top
   * and bottom edges (the messages' `vertical-offset-estimate`) and use it
   * once it is known, a few frames after something moves: cameras at
   * slightly different heights need no setting.  Off,
   * #GstRelDisp:vertical-offset is used as it is.
   */
  {PROP_ESTIMATE_VERTICAL_OFFSET, "estimate-vertical-offset",
        "Estimate vertical offset",
        "Estimate the cameras' vertical offset from the objects and use it "
        "(off: vertical-offset as set)", G_TYPE_BOOLEAN,
      FIELD (estimate_vertical_offset), 0, 1, FALSE},
  /**
   * GstRelDisp:distance-scale:
   *
   * f * B in pixel-metres: distance = distance-scale / (disparity +
   * disparity-offset).  0 takes it from #GstRelDisp:baseline and
   * #GstRelDisp:hfov.  Set by #GstRelDisp::calibrate.
   */
  {PROP_DISTANCE_SCALE, "distance-scale", "Distance scale",
      "Focal length times baseline in pixel-metres (0 = from baseline and "
        "hfov)", G_TYPE_DOUBLE, FIELD (distance_scale), 0.0, 1e9, TRUE},
  /**
   * GstRelDisp:smoothing:
   *
   * Smooths each object's disparity over time with a One-Euro filter: its
   * time constant when the object is still, in seconds (0 = off).  The
   * filter opens up as the disparity moves (#GstRelDisp:smoothing-beta),
   * so that a moving object is followed without lag.  `raw-disparity`
   * keeps the unsmoothed value.
   */
  {PROP_SMOOTHING, "smoothing", "Smoothing",
      "Time constant in seconds of the disparity smoothing at rest "
        "(0 = off)", G_TYPE_DOUBLE, FIELD (smoothing), 0.0, 60.0, TRUE},
  /**
   * GstRelDisp:smoothing-beta:
   *
   * How fast the smoothing opens up with the speed of the disparity (Hz
   * per px/s, the One-Euro filter's beta).
   */
  {PROP_SMOOTHING_BETA, "smoothing-beta", "Smoothing beta",
        "How fast the smoothing opens up as the disparity changes, in Hz per "
        "px/s (the One-Euro filter's beta)", G_TYPE_DOUBLE,
      FIELD (smoothing_beta), 0.0, 100.0, TRUE},
  /**
   * GstRelDisp:time-offset:
   *
   * Free-running cameras: how many nanoseconds later the right camera
   * exposes than its buffers' timestamps say, relative to the left one.
   * Each object's right-camera extremities are brought to the left
   * camera's instant by the object's image speed, from the buffers'
   * timestamps plus this.  With #GstRelDisp:estimate-time-offset the
   * offset estimated from the motion replaces it once it is known.
   */
  {PROP_TIME_OFFSET, "time-offset", "Time offset",
        "Nanoseconds the right camera exposes later than its timestamps say "
        "(free-running cameras)", G_TYPE_INT64, FIELD (time_offset_ns),
      -1e9, 1e9, FALSE},
  /**
   * GstRelDisp:estimate-time-offset:
   *
   * Estimate the cameras' time offset from objects moving sideways (the
   * messages' `time-offset-estimate`) and use it once it is known and
   * clearly not zero.  Off, #GstRelDisp:time-offset is used as it is.
   */
  {PROP_ESTIMATE_TIME_OFFSET, "estimate-time-offset", "Estimate time offset",
        "Estimate the cameras' time offset from sideways motion and use it "
        "(off: time-offset as set)", G_TYPE_BOOLEAN,
      FIELD (estimate_time_offset), 0, 1, FALSE},
  /**
   * GstRelDisp:k1:
   *
   * Radial lens distortion k1 of both cameras (Brown-Conrady, in image
   * coordinates normalised by the focal length from #GstRelDisp:hfov;
   * negative is barrel, as in most webcams).  Taken out of the extremity
   * coordinates, not out of the picture; needs #GstRelDisp:hfov.  OpenCV's
   * calibrateCamera() gives it as the first distortion coefficient.
   */
  {PROP_K1, "k1", "Radial distortion k1",
        "Radial lens distortion k1 in normalised image coordinates "
        "(0 = none; needs hfov)", G_TYPE_DOUBLE, FIELD (k1), -1.0, 1.0,
      FALSE},
  /**
   * GstRelDisp:k2:
   *
   * Radial lens distortion k2 (the r^4 term), as #GstRelDisp:k1.
   */
  {PROP_K2, "k2", "Radial distortion k2",
      "Radial lens distortion k2 (the r^4 term) in normalised image "
        "coordinates (0 = none)", G_TYPE_DOUBLE, FIELD (k2), -1.0, 1.0, FALSE},
  /**
   * GstRelDisp:min-confidence:
   *
   * An object measured with less confidence than this is still listed in
   * the messages and the meta, with its boxes, but is not valid: no
   * disparity or distance is reported for it, and it is not the nearest
   * object.  0 reports every object that has a pair.
   */
  {PROP_MIN_CONFIDENCE, "min-confidence", "Minimum confidence",
        "Objects measured with less confidence (0..1) are not valid "
        "(0 = report every object)", G_TYPE_DOUBLE, FIELD (min_confidence),
      0.0, 1.0, TRUE},
  /**
   * GstRelDisp:hold-time:
   *
   * An object measured before and not in this frame (a waving arm at the
   * turn of its wave, a mover that stopped, pairs refused for a frame) is
   * still listed for up to this many seconds, with `held` counting the
   * frames since its measurement: not valid, its `disparity` and
   * `distance` those of its last measurement.  Only a mover that stayed in
   * place away from the sides of the picture, whose depth was steady and
   * where no valid object now moves, is held.  At most 2.5 s, as long as
   * an unseen object's id is kept; 0 drops an object as soon as it is not
   * measured.
   */
  {PROP_HOLD_TIME, "hold-time", "Hold time",
        "Seconds an object no longer measured is still listed with its last "
        "measurement, not valid (0 = never)", G_TYPE_DOUBLE,
      FIELD (hold_time), 0.0, 2.5, TRUE},
};

#undef FIELD
#undef SIDE

G_STATIC_ASSERT (G_N_ELEMENTS (core_properties) == PROP_LAST_CORE);

#define ANALYSIS_FORMATS "{ GRAY8, I420, YV12, NV12, NV21, Y42B, Y444, " \
  "YUY2, UYVY, RGB, BGR, RGBx, BGRx, xRGB, xBGR, RGBA, BGRA, ARGB, ABGR }"
#define OUTPUT_FORMATS "{ I420, YV12, NV12, NV21, Y42B, Y444, GRAY8, " \
  "YUY2, UYVY, RGB, BGR, RGBx, BGRx, xRGB, xBGR, RGBA, BGRA, ARGB, ABGR }"

static GstStaticPadTemplate sink_left_template =
GST_STATIC_PAD_TEMPLATE ("sink_left", GST_PAD_SINK, GST_PAD_ALWAYS,
    GST_STATIC_CAPS (GST_VIDEO_CAPS_MAKE (ANALYSIS_FORMATS)));

static GstStaticPadTemplate sink_right_template =
GST_STATIC_PAD_TEMPLATE ("sink_right", GST_PAD_SINK, GST_PAD_ALWAYS,
    GST_STATIC_CAPS (GST_VIDEO_CAPS_MAKE (ANALYSIS_FORMATS)));

static GstStaticPadTemplate src_template =
GST_STATIC_PAD_TEMPLATE ("src", GST_PAD_SRC, GST_PAD_ALWAYS,
    GST_STATIC_CAPS (GST_VIDEO_CAPS_MAKE (OUTPUT_FORMATS)));

enum
{
  SIGNAL_CALIBRATE,
  LAST_SIGNAL
};

static guint gst_reldisp_signals[LAST_SIGNAL];

#define gst_reldisp_parent_class parent_class
G_DEFINE_TYPE_WITH_CODE (GstRelDisp, gst_reldisp, GST_TYPE_VIDEO_AGGREGATOR,
    GST_DEBUG_CATEGORY_INIT (gst_reldisp_debug, "reldisp", 0,
        "relative disparity from motion"))
GST_ELEMENT_REGISTER_DEFINE (reldisp, "reldisp", GST_RANK_NONE,
    GST_TYPE_RELDISP)

GType
gst_reldisp_output_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_RELDISP_OUTPUT_SIDE_BY_SIDE, "Both views, left then right",
        "side-by-side"},
    {GST_RELDISP_OUTPUT_LEFT, "The left view", "left"},
    {GST_RELDISP_OUTPUT_RIGHT, "The right view", "right"},
    {GST_RELDISP_OUTPUT_MOTION, "The two motion masks side by side",
        "motion"},
    {0, NULL, NULL}
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstRelDispOutput", values);
    g_once_init_leave (&type, t);
  }
  return type;
}

static void gst_reldisp_finalize (GObject * object);
static void gst_reldisp_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec);
static void gst_reldisp_get_property (GObject * object, guint prop_id,
    GValue * value, GParamSpec * pspec);
static gboolean gst_reldisp_sink_event (GstAggregator * agg,
    GstAggregatorPad * pad, GstEvent * event);
static gboolean gst_reldisp_start (GstAggregator * agg);
static gboolean gst_reldisp_stop (GstAggregator * agg);
static gboolean gst_reldisp_propose_allocation (GstAggregator * agg,
    GstAggregatorPad * pad, GstQuery * decide_query, GstQuery * query);
static GstFlowReturn gst_reldisp_flush (GstAggregator * agg);
static GstFlowReturn gst_reldisp_aggregate_frames (GstVideoAggregator * vagg,
    GstBuffer * outbuf);
static gboolean gst_reldisp_calibrate (GstRelDisp * self, gdouble distance);

static GParamSpec *
core_property_spec (const CoreProperty * p, const ReldispParams * defaults)
{
  const guint8 *field = (const guint8 *) defaults + p->offset;
  GParamFlags flags = G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
      G_PARAM_STATIC_STRINGS;

  if (p->controllable)
    flags |= GST_PARAM_CONTROLLABLE;
  switch (p->type) {
    case G_TYPE_INT:
      return g_param_spec_int (p->name, p->nick, p->blurb, (gint) p->minimum,
          (gint) p->maximum, *(const gint *) field, flags);
    case G_TYPE_UINT:
      return g_param_spec_uint (p->name, p->nick, p->blurb,
          (guint) p->minimum, (guint) p->maximum,
          (guint) * (const gint *) field, flags);
    case G_TYPE_BOOLEAN:
      return g_param_spec_boolean (p->name, p->nick, p->blurb,
          *(const gint *) field != 0, flags);
    case G_TYPE_INT64:
      return g_param_spec_int64 (p->name, p->nick, p->blurb,
          (gint64) p->minimum, (gint64) p->maximum, *(const gint64 *) field,
          flags);
    case G_TYPE_DOUBLE:
    default:
      return g_param_spec_double (p->name, p->nick, p->blurb, p->minimum,
          p->maximum, *(const gdouble *) field, flags);
  }
}

static void
gst_reldisp_class_init (GstRelDispClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstAggregatorClass *agg_class = GST_AGGREGATOR_CLASS (klass);
  GstVideoAggregatorClass *vagg_class = GST_VIDEO_AGGREGATOR_CLASS (klass);
  ReldispParams defaults;
  guint i;

  gobject_class->finalize = gst_reldisp_finalize;
  gobject_class->set_property = gst_reldisp_set_property;
  gobject_class->get_property = gst_reldisp_get_property;

  reldisp_params_init_defaults (&defaults);
  for (i = 0; i < G_N_ELEMENTS (core_properties); i++)
    g_object_class_install_property (gobject_class, core_properties[i].id,
        core_property_spec (&core_properties[i], &defaults));

  /**
   * GstRelDisp:output:
   *
   * What the source pad outputs; changing it while playing renegotiates.
   */
  g_object_class_install_property (gobject_class, PROP_OUTPUT,
      g_param_spec_enum ("output", "Output",
          "What the output picture shows: both camera views side by side, "
          "one of them, or the two motion masks", GST_TYPE_RELDISP_OUTPUT,
          DEFAULT_OUTPUT, G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:annotate:
   *
   * Draw the extremities (vertical lines), the motion boxes and a label with
   * the disparity and distance on the output.
   */
  g_object_class_install_property (gobject_class, PROP_ANNOTATE,
      g_param_spec_boolean ("annotate", "Annotate",
          "Draw extremities, motion boxes and the measurement on the output",
          DEFAULT_ANNOTATE, G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:post-messages:
   *
   * Post a "reldisp" element message per frame or per interval.
   */
  g_object_class_install_property (gobject_class, PROP_POST_MESSAGES,
      g_param_spec_boolean ("post-messages", "Post messages",
          "Post a \"reldisp\" element message with the measurement",
          DEFAULT_POST_MESSAGES,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:message-interval:
   *
   * 0 posts a message per output frame; otherwise one message summarises
   * each interval of this many nanoseconds of running time.
   */
  g_object_class_install_property (gobject_class, PROP_MESSAGE_INTERVAL,
      g_param_spec_uint64 ("message-interval", "Message interval",
          "Nanoseconds of running time summarised by one message "
          "(0 = one message per frame)", 0, G_MAXUINT64,
          DEFAULT_MESSAGE_INTERVAL,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp::calibrate:
   * @reldisp: the element
   * @distance: the nearest object's true distance in metres
   *
   * One-point calibration on the nearest valid object of the last frame.
   * With #GstRelDisp:baseline and #GstRelDisp:hfov unknown it solves
   * #GstRelDisp:distance-scale; with them known it solves
   * #GstRelDisp:disparity-offset (convergent cameras); a second call with
   * the object at a clearly different distance solves both.  The solved
   * properties are updated (notify) and a "reldisp-calibrated" element
   * message is posted with `distance`, `disparity`, `distance-scale`,
   * `disparity-offset`, `solved-scale`, `solved-offset` and `points`, so
   * that the values can be saved.  On failure (no object in view, a
   * distance that is not positive) a warning names the reason.
   *
   * Returns: whether the calibration was done
   */
  gst_reldisp_signals[SIGNAL_CALIBRATE] =
      g_signal_new_class_handler ("calibrate", G_TYPE_FROM_CLASS (klass),
      G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION,
      G_CALLBACK (gst_reldisp_calibrate), NULL, NULL, NULL, G_TYPE_BOOLEAN, 1,
      G_TYPE_DOUBLE);

  gst_element_class_add_static_pad_template_with_gtype (element_class,
      &sink_left_template, GST_TYPE_VIDEO_AGGREGATOR_CONVERT_PAD);
  gst_element_class_add_static_pad_template_with_gtype (element_class,
      &sink_right_template, GST_TYPE_VIDEO_AGGREGATOR_CONVERT_PAD);
  gst_element_class_add_static_pad_template_with_gtype (element_class,
      &src_template, GST_TYPE_AGGREGATOR_PAD);

  gst_element_class_set_static_metadata (element_class,
      "Relative disparity from motion", "Filter/Analyzer/Video",
      "Measures how near moving objects are from two uncalibrated cameras",
      "gst-reldisp developers");

  agg_class->sink_event = GST_DEBUG_FUNCPTR (gst_reldisp_sink_event);
  agg_class->sink_query = GST_DEBUG_FUNCPTR (gst_reldisp_sink_query);
  agg_class->start = GST_DEBUG_FUNCPTR (gst_reldisp_start);
  agg_class->stop = GST_DEBUG_FUNCPTR (gst_reldisp_stop);
  agg_class->flush = GST_DEBUG_FUNCPTR (gst_reldisp_flush);
  agg_class->propose_allocation =
      GST_DEBUG_FUNCPTR (gst_reldisp_propose_allocation);
  agg_class->fixate_src_caps = GST_DEBUG_FUNCPTR (gst_reldisp_fixate_src_caps);
  vagg_class->update_caps = GST_DEBUG_FUNCPTR (gst_reldisp_update_caps);
  vagg_class->find_best_format =
      GST_DEBUG_FUNCPTR (gst_reldisp_find_best_format);
  vagg_class->aggregate_frames =
      GST_DEBUG_FUNCPTR (gst_reldisp_aggregate_frames);

  gst_type_mark_as_plugin_api (GST_TYPE_RELDISP_OUTPUT, 0);

  /* Registered here so that a pipeline can read the metas as soon as the
   * element exists. */
  gst_reldisp_meta_get_info ();
  gst_reldisp_custom_meta_get_info ();
}

/* A camera unlinked while streaming (an application removing it) counts as
 * ended: the aggregator would otherwise wait for it for ever.  Called from
 * the thread that unlinks. */
static void
on_pad_unlinked (GstPad * pad, G_GNUC_UNUSED GstPad * peer,
    G_GNUC_UNUSED gpointer user_data)
{
  GstElement *element = gst_pad_get_parent_element (pad);

  if (!element)
    return;
  if (GST_STATE (element) >= GST_STATE_PAUSED ||
      GST_STATE_PENDING (element) >= GST_STATE_PAUSED) {
    GST_INFO_OBJECT (pad, "unlinked while streaming: treated as EOS");
    gst_pad_send_event (pad, gst_event_new_eos ());
  }
  gst_object_unref (element);
}

static GstVideoAggregatorPad *
add_always_pad (GstRelDisp * self, const gchar * name)
{
  GstElementClass *klass = GST_ELEMENT_GET_CLASS (self);
  GstPadTemplate *templ = gst_element_class_get_pad_template (klass, name);
  GstPad *pad = g_object_new (GST_TYPE_VIDEO_AGGREGATOR_CONVERT_PAD,
      "name", name, "direction", GST_PAD_SINK, "template", templ, NULL);

  g_signal_connect (pad, "unlinked", G_CALLBACK (on_pad_unlinked), NULL);
  gst_element_add_pad (GST_ELEMENT (self), pad);
  return GST_VIDEO_AGGREGATOR_PAD (pad);
}

static void
gst_reldisp_init (GstRelDisp * self)
{
  GstRelDispSettings *s = &self->settings;

  reldisp_params_init_defaults (&s->params);
  s->output = DEFAULT_OUTPUT;
  s->annotate = DEFAULT_ANNOTATE;
  s->post_messages = DEFAULT_POST_MESSAGES;
  s->message_interval = DEFAULT_MESSAGE_INTERVAL;
  g_mutex_init (&self->analyzer_lock);

  self->pads[RELDISP_CAMERA_LEFT] = add_always_pad (self, "sink_left");
  self->pads[RELDISP_CAMERA_RIGHT] = add_always_pad (self, "sink_right");
}

static void
gst_reldisp_finalize (GObject * object)
{
  GstRelDisp *self = GST_RELDISP (object);

  gst_reldisp_free_state (&self->state);
  g_mutex_clear (&self->analyzer_lock);
  G_OBJECT_CLASS (parent_class)->finalize (object);
}

static void
set_core_property (ReldispParams * params, const CoreProperty * p,
    const GValue * value)
{
  guint8 *field = (guint8 *) params + p->offset;

  switch (p->type) {
    case G_TYPE_INT:
      *(gint *) field = g_value_get_int (value);
      break;
    case G_TYPE_UINT:
      *(gint *) field = (gint) g_value_get_uint (value);
      break;
    case G_TYPE_BOOLEAN:
      *(gint *) field = g_value_get_boolean (value) ? 1 : 0;
      break;
    case G_TYPE_INT64:
      *(gint64 *) field = g_value_get_int64 (value);
      break;
    case G_TYPE_DOUBLE:
    default:
      *(gdouble *) field = g_value_get_double (value);
      break;
  }
}

static void
get_core_property (const ReldispParams * params, const CoreProperty * p,
    GValue * value)
{
  const guint8 *field = (const guint8 *) params + p->offset;

  switch (p->type) {
    case G_TYPE_INT:
      g_value_set_int (value, *(const gint *) field);
      break;
    case G_TYPE_UINT:
      g_value_set_uint (value, (guint) * (const gint *) field);
      break;
    case G_TYPE_BOOLEAN:
      g_value_set_boolean (value, *(const gint *) field != 0);
      break;
    case G_TYPE_INT64:
      g_value_set_int64 (value, *(const gint64 *) field);
      break;
    case G_TYPE_DOUBLE:
    default:
      g_value_set_double (value, *(const gdouble *) field);
      break;
  }
}

static void
gst_reldisp_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  GstRelDisp *self = GST_RELDISP (object);
  GstRelDispSettings *s = &self->settings;
  gboolean reconfigure = FALSE;

  GST_OBJECT_LOCK (self);
  if (prop_id > PROP_0 && prop_id <= PROP_LAST_CORE) {
    set_core_property (&s->params, &core_properties[prop_id - 1], value);
  } else {
    switch (prop_id) {
      case PROP_OUTPUT:{
        GstRelDispOutput output = g_value_get_enum (value);

        reconfigure = output != s->output;
        s->output = output;
        break;
      }
      case PROP_ANNOTATE:
        s->annotate = g_value_get_boolean (value);
        break;
      case PROP_POST_MESSAGES:
        s->post_messages = g_value_get_boolean (value);
        break;
      case PROP_MESSAGE_INTERVAL:
        s->message_interval = g_value_get_uint64 (value);
        break;
      default:
        G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
        break;
    }
  }
  GST_OBJECT_UNLOCK (self);

  /* The output size depends on the output mode. */
  if (reconfigure)
    gst_pad_mark_reconfigure (GST_AGGREGATOR_SRC_PAD (self));
}

static void
gst_reldisp_get_property (GObject * object, guint prop_id, GValue * value,
    GParamSpec * pspec)
{
  GstRelDisp *self = GST_RELDISP (object);
  GstRelDispSettings *s = &self->settings;

  GST_OBJECT_LOCK (self);
  if (prop_id > PROP_0 && prop_id <= PROP_LAST_CORE) {
    get_core_property (&s->params, &core_properties[prop_id - 1], value);
  } else {
    switch (prop_id) {
      case PROP_OUTPUT:
        g_value_set_enum (value, s->output);
        break;
      case PROP_ANNOTATE:
        g_value_set_boolean (value, s->annotate);
        break;
      case PROP_POST_MESSAGES:
        g_value_set_boolean (value, s->post_messages);
        break;
      case PROP_MESSAGE_INTERVAL:
        g_value_set_uint64 (value, s->message_interval);
        break;
      default:
        G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
        break;
    }
  }
  GST_OBJECT_UNLOCK (self);
}

static void
reset_stream_state (GstRelDispState * state)
{
  gint c;

  if (state->analyzer)
    reldisp_analyzer_reset (state->analyzer);
  gst_reldisp_release_kept_frames (state);
  for (c = 0; c < 2; c++) {
    state->last_buffer[c] = NULL;
    state->last_pts[c] = GST_CLOCK_TIME_NONE;
  }
  gst_reldisp_summary_reset (&state->summary);
}

/* Both cameras are needed: with one pad unlinked the aggregator would wait
 * for it for ever.  Checked when the first camera's stream starts (not at a
 * state change: applications and test harnesses link pads after that). */
static gboolean
gst_reldisp_sink_event (GstAggregator * agg, GstAggregatorPad * pad,
    GstEvent * event)
{
  GstRelDisp *self = GST_RELDISP (agg);

  if (GST_EVENT_TYPE (event) == GST_EVENT_STREAM_START) {
    gint c;

    for (c = 0; c < 2; c++) {
      GstPad *other = GST_PAD (self->pads[c]);

      if (!gst_pad_is_linked (other)) {
        GST_ELEMENT_ERROR (self, CORE, PAD,
            ("The %s pad of reldisp is not linked: reldisp needs two "
                "cameras, one on sink_left and one on sink_right.",
                GST_PAD_NAME (other)),
            ("sink_event: stream-start on %s while %s has no peer",
                GST_PAD_NAME (pad), GST_PAD_NAME (other)));
        gst_event_unref (event);
        return FALSE;
      }
    }
  }
  return GST_AGGREGATOR_CLASS (parent_class)->sink_event (agg, pad, event);
}

static gboolean
gst_reldisp_start (GstAggregator * agg)
{
  GstRelDisp *self = GST_RELDISP (agg);
  const gchar *why = NULL;

  g_mutex_lock (&self->analyzer_lock);
  gst_reldisp_free_state (&self->state);
  self->state.analyzer = reldisp_analyzer_new (NULL, &why);
  if (self->state.analyzer)
    reldisp_analyzer_set_frame_keeping (self->state.analyzer,
        RELDISP_FRAMES_KEPT_BY_CALLER);
  g_mutex_unlock (&self->analyzer_lock);
  if (!self->state.analyzer) {
    GST_ELEMENT_ERROR (self, RESOURCE, FAILED,
        ("Could not create the disparity analyzer: %s", why),
        ("reldisp_analyzer_new() failed: %s", why));
    return FALSE;
  }
  reset_stream_state (&self->state);
  self->state.alignment_warned = FALSE;
  return GST_AGGREGATOR_CLASS (parent_class)->start (agg);
}

static gboolean
gst_reldisp_stop (GstAggregator * agg)
{
  GstRelDisp *self = GST_RELDISP (agg);
  gboolean ret = GST_AGGREGATOR_CLASS (parent_class)->stop (agg);

  g_mutex_lock (&self->analyzer_lock);
  gst_reldisp_free_state (&self->state);
  g_mutex_unlock (&self->analyzer_lock);
  return ret;
}

/* Each camera's frame before the current one stays in use (the core reads
 * it in place): upstream pools are asked for room for both, so that a
 * small capture pool is not drained. */
#define KEPT_BUFFERS_PER_CAMERA 2

static gboolean
gst_reldisp_propose_allocation (GstAggregator * agg, GstAggregatorPad * pad,
    GstQuery * decide_query, GstQuery * query)
{
  GstAggregatorClass *parent = GST_AGGREGATOR_CLASS (parent_class);
  GstCaps *caps = NULL;
  GstVideoInfo info;

  if (parent->propose_allocation && !parent->propose_allocation (agg, pad,
          decide_query, query))
    return FALSE;
  gst_query_parse_allocation (query, &caps, NULL);
  if (caps && gst_video_info_from_caps (&info, caps)
      && gst_query_get_n_allocation_pools (query) == 0)
    gst_query_add_allocation_pool (query, NULL, info.size,
        KEPT_BUFFERS_PER_CAMERA, 0);
  return TRUE;
}

static GstFlowReturn
gst_reldisp_flush (GstAggregator * agg)
{
  GstRelDisp *self = GST_RELDISP (agg);

  /* No difference is ever taken across a flush (a seek). */
  g_mutex_lock (&self->analyzer_lock);
  reset_stream_state (&self->state);
  g_mutex_unlock (&self->analyzer_lock);
  return GST_AGGREGATOR_CLASS (parent_class)->flush (agg);
}

/* ------------------------------------------------------------------------ */
/* One stereo frame                                                         */

static void
frame_times (GstRelDisp * self, GstBuffer * outbuf, GstRelDispTimes * times)
{
  GstSegment *segment = &GST_AGGREGATOR_PAD (GST_AGGREGATOR_SRC_PAD
      (self))->segment;

  times->timestamp = GST_BUFFER_PTS (outbuf);
  times->duration = GST_BUFFER_DURATION (outbuf);
  times->running_time = gst_segment_to_running_time (segment, GST_FORMAT_TIME,
      times->timestamp);
  times->stream_time = gst_segment_to_stream_time (segment, GST_FORMAT_TIME,
      times->timestamp);
}

/* This frame's settings, after controlled properties were brought to its
 * stream time (GstVideoAggregator syncs only its pads'). */
static void
take_settings (GstRelDisp * self, const GstRelDispTimes * times,
    GstRelDispSettings * settings)
{
  if (GST_CLOCK_TIME_IS_VALID (times->stream_time))
    gst_object_sync_values (GST_OBJECT (self), times->stream_time);
  GST_OBJECT_LOCK (self);
  *settings = self->settings;
  GST_OBJECT_UNLOCK (self);
}

static GstFlowReturn
gst_reldisp_aggregate_frames (GstVideoAggregator * vagg, GstBuffer * outbuf)
{
  GstRelDisp *self = GST_RELDISP (vagg);
  GstRelDispSettings settings;
  GstRelDispTimes times;
  GstRelDispInputs inputs;
  GstStructure *message = NULL;
  ReldispResult result;
  gboolean has_distance;
  GstFlowReturn ret;

  frame_times (self, outbuf, &times);
  take_settings (self, &times, &settings);
  /* The core's rule for when a metric distance is known. */
  has_distance = reldisp_distance_from_disparity (&settings.params, 1, 1.0,
      NULL, NULL);

  g_mutex_lock (&self->analyzer_lock);
  if (!self->state.analyzer) {
    g_mutex_unlock (&self->analyzer_lock);
    return GST_FLOW_NOT_NEGOTIATED;
  }
  ret = gst_reldisp_check_analyzer_status (self,
      reldisp_analyzer_set_params (self->state.analyzer, &settings.params),
      "reldisp_analyzer_set_params");
  g_mutex_unlock (&self->analyzer_lock);
  if (ret != GST_FLOW_OK)
    return ret;

  ret = gst_reldisp_read_inputs (self, &inputs);
  if (ret == GST_FLOW_OK)
    ret = gst_reldisp_analyse (self, &settings, &inputs, &times, &result);
  if (ret == GST_FLOW_OK)
    ret = gst_reldisp_compose (self, outbuf, &settings, &inputs, &result,
        has_distance);
  if (ret == GST_FLOW_OK)
    message = gst_reldisp_report (self, outbuf, &settings, &result, &times,
        has_distance);
  gst_reldisp_unmap_inputs (&inputs);

  /* Posted with no lock held. */
  if (message)
    gst_element_post_message (GST_ELEMENT (self),
        gst_message_new_element (GST_OBJECT (self), message));
  return ret;
}

static gboolean
gst_reldisp_calibrate (GstRelDisp * self, gdouble distance)
{
  ReldispCalibration calibration;
  ReldispStatus status = RELDISP_ERROR_NOT_READY;
  gchar *why = NULL;
  GstStructure *s;

  g_mutex_lock (&self->analyzer_lock);
  if (self->state.analyzer) {
    status = reldisp_analyzer_calibrate (self->state.analyzer, distance,
        &calibration);
    if (status != RELDISP_OK)
      why = g_strdup (reldisp_analyzer_last_error (self->state.analyzer));
  } else {
    why = g_strdup ("reldisp is not running (no frames seen yet)");
  }
  g_mutex_unlock (&self->analyzer_lock);

  if (status != RELDISP_OK) {
    GST_ELEMENT_WARNING (self, STREAM, FAILED,
        ("Could not calibrate at %g m: %s", distance, why),
        ("calibrate: reldisp_analyzer_calibrate() returned %s",
            reldisp_status_to_string (status)));
    g_free (why);
    return FALSE;
  }

  GST_OBJECT_LOCK (self);
  self->settings.params.distance_scale = calibration.distance_scale;
  self->settings.params.disparity_offset = calibration.disparity_offset;
  GST_OBJECT_UNLOCK (self);
  GST_INFO_OBJECT (self, "calibrated at %g m (disparity %.3f px): "
      "distance-scale %.4f, disparity-offset %.4f", distance,
      calibration.disparity, calibration.distance_scale,
      calibration.disparity_offset);
  g_object_notify (G_OBJECT (self), "distance-scale");
  g_object_notify (G_OBJECT (self), "disparity-offset");

  s = gst_structure_new ("reldisp-calibrated",
      "distance", G_TYPE_DOUBLE, calibration.distance,
      "disparity", G_TYPE_DOUBLE, calibration.disparity,
      "distance-scale", G_TYPE_DOUBLE, calibration.distance_scale,
      "disparity-offset", G_TYPE_DOUBLE, calibration.disparity_offset,
      "solved-scale", G_TYPE_BOOLEAN, calibration.solved_scale != 0,
      "solved-offset", G_TYPE_BOOLEAN, calibration.solved_offset != 0,
      "points", G_TYPE_UINT, calibration.points, NULL);
  gst_element_post_message (GST_ELEMENT (self),
      gst_message_new_element (GST_OBJECT (self), s));
  return TRUE;
}
