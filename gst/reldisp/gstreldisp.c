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
 *   extremity minus the right camera's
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
 *   (gdouble): its disparity before #GstRelDisp:smoothing
 * - `objects` (GstValueList of GstStructure "object"): every object seen by
 *   both cameras, nearest valid first, each with `id`, `age`, `valid`,
 *   `disparity`, `raw-disparity`, the extremity fields, `relative-distance`,
 *   `distance` (when known), `vertical-offset`, `left-box` and `right-box`
 * - `left-unmatched`, `right-unmatched` (guint): moving regions of one
 *   camera that nothing in the other matched
 * - `vertical-offset-estimate`, `far-disparity` (gdouble): running
 *   estimates of the cameras' alignment, once known (the vertical offset;
 *   the disparity of the farthest movers, negative for toed-in cameras)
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

#include <gst/video/video.h>

#include "gstreldisp.h"
#include "reldisp.h"
#include "reldisp-canvas.h"
#include "reldisp-core.h"

GST_DEBUG_CATEGORY_STATIC (gst_reldisp_debug);
#define GST_CAT_DEFAULT gst_reldisp_debug

#define DEFAULT_THRESHOLD 0
#define DEFAULT_BLUR_SIGMA 1.0
#define DEFAULT_MIN_PIXELS 4
#define DEFAULT_BORDER_MARGIN 2
#define DEFAULT_VERTICAL_TOLERANCE 12.0
#define DEFAULT_NOISE_FACTOR 8.0
#define DEFAULT_BASELINE 0.0
#define DEFAULT_HFOV 0.0
#define DEFAULT_DISPARITY_OFFSET 0.0
#define DEFAULT_OUTPUT GST_RELDISP_OUTPUT_SIDE_BY_SIDE
#define DEFAULT_ANNOTATE TRUE
#define DEFAULT_POST_MESSAGES TRUE
#define DEFAULT_MESSAGE_INTERVAL 0
#define DEFAULT_SEPARATE_OBJECTS TRUE
#define DEFAULT_MAX_OBJECTS 8
#define DEFAULT_MIN_AREA 24
#define DEFAULT_MERGE_DISTANCE 16
#define DEFAULT_MIN_DISPARITY -32.0
#define DEFAULT_MAX_DISPARITY 0.0
#define DEFAULT_VERTICAL_OFFSET 0.0
#define DEFAULT_DISTANCE_SCALE 0.0
#define DEFAULT_SMOOTHING 0.0
#define DEFAULT_SMOOTHING_BETA 0.02

#define MAX_HFOV 179.0

enum
{
  PROP_0,
  PROP_THRESHOLD,
  PROP_BLUR_SIGMA,
  PROP_MIN_PIXELS,
  PROP_BORDER_MARGIN,
  PROP_VERTICAL_TOLERANCE,
  PROP_NOISE_FACTOR,
  PROP_BASELINE,
  PROP_HFOV,
  PROP_DISPARITY_OFFSET,
  PROP_OUTPUT,
  PROP_ANNOTATE,
  PROP_POST_MESSAGES,
  PROP_MESSAGE_INTERVAL,
  PROP_SEPARATE_OBJECTS,
  PROP_MAX_OBJECTS,
  PROP_MIN_AREA,
  PROP_MERGE_DISTANCE,
  PROP_MIN_DISPARITY,
  PROP_MAX_DISPARITY,
  PROP_VERTICAL_OFFSET,
  PROP_DISTANCE_SCALE,
  PROP_SMOOTHING,
  PROP_SMOOTHING_BETA,
};

#define ANALYSIS_FORMATS "{ GRAY8, I420, YV12, NV12, NV21, Y42B, Y444, " \
  "YUY2, UYVY, RGB, BGR, RGBx, BGRx, xRGB, xBGR, RGBA, BGRA, ARGB, ABGR }"
#define OUTPUT_FORMATS "{ I420, YV12, NV12, NV21, Y42B, Y444, GRAY8, " \
  "RGB, BGR, RGBx, BGRx, xRGB, xBGR, RGBA, BGRA, ARGB, ABGR }"

static GstStaticPadTemplate sink_left_template =
GST_STATIC_PAD_TEMPLATE ("sink_left", GST_PAD_SINK, GST_PAD_ALWAYS,
    GST_STATIC_CAPS (GST_VIDEO_CAPS_MAKE (ANALYSIS_FORMATS)));

static GstStaticPadTemplate sink_right_template =
GST_STATIC_PAD_TEMPLATE ("sink_right", GST_PAD_SINK, GST_PAD_ALWAYS,
    GST_STATIC_CAPS (GST_VIDEO_CAPS_MAKE (ANALYSIS_FORMATS)));

static GstStaticPadTemplate src_template =
GST_STATIC_PAD_TEMPLATE ("src", GST_PAD_SRC, GST_PAD_ALWAYS,
    GST_STATIC_CAPS (GST_VIDEO_CAPS_MAKE (OUTPUT_FORMATS)));

/* Property values; read and written under the object lock, copied once per
 * frame. */
typedef struct
{
  gint threshold;
  gdouble blur_sigma;
  guint min_pixels;
  guint border_margin;
  gdouble vertical_tolerance;
  gdouble noise_factor;
  gdouble baseline;
  gdouble hfov;
  gdouble disparity_offset;
  GstRelDispOutput output;
  gboolean annotate;
  gboolean post_messages;
  guint64 message_interval;
  gboolean separate_objects;
  guint max_objects;
  guint min_area;
  guint merge_distance;
  gdouble min_disparity;
  gdouble max_disparity;
  gdouble vertical_offset;
  gdouble distance_scale;
  gdouble smoothing;
  gdouble smoothing_beta;
} GstRelDispSettings;

/* Sums over a message interval. */
typedef struct
{
  guint frames;
  guint valid_frames;
  GstClockTime first_pts;
  GstClockTime first_running_time;
  GstClockTime end_pts;
  gdouble disparity_sum;
  guint leftmost_count;
  gdouble leftmost_sum;
  guint rightmost_count;
  gdouble rightmost_sum;
  guint offset_count;
  gdouble offset_sum;
  gboolean have_box[2];
  gdouble box[2][4];
  gint width;
  guint brightness_changes;
} GstRelDispSummary;

/* Streaming state: touched only from the aggregator's streaming thread
 * (aggregate_frames, flush) and from start/stop when no streaming happens. */
typedef struct
{
  ReldispAnalyzer *analyzer;
  /* Identity of the last buffer analysed per camera; never dereferenced. */
  gconstpointer last_buffer[2];
  GstClockTime last_pts[2];
  /* The frame last given to the core per camera.  The core reads it in
   * place as the camera's previous frame (RELDISP_FRAMES_KEPT_BY_CALLER)
   * instead of copying every frame, so it stays mapped until the camera's
   * next frame has been given. */
  GstVideoFrame kept[2];
  gboolean kept_mapped[2];
  /* Luma extracted from packed and RGB formats: two buffers per camera,
   * the kept frame's and the next one's (luma_slot). */
  guint8 *luma[2][2];
  gsize luma_size[2][2];
  gint luma_slot[2];
  /* The motion masks. */
  guint8 *mask[2];
  gsize mask_size[2];
  GstRelDispSummary summary;
} GstRelDispState;

struct _GstRelDisp
{
  GstVideoAggregator parent;

  /* The two Always pads, owned by the element. */
  GstVideoAggregatorPad *pads[2];

  /* Protected by the object lock. */
  GstRelDispSettings settings;

  GstRelDispState state;
  /* Held while the analyzer is used, created or freed: the calibrate
   * signal reaches it from an application thread. */
  GMutex analyzer_lock;
};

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
static GstCaps *gst_reldisp_fixate_src_caps (GstAggregator * agg,
    GstCaps * caps);
static GstCaps *gst_reldisp_update_caps (GstVideoAggregator * vagg,
    GstCaps * caps);
static GstFlowReturn gst_reldisp_aggregate_frames (GstVideoAggregator * vagg,
    GstBuffer * outbuf);
static gboolean gst_reldisp_calibrate (GstRelDisp * self, gdouble distance);

static void
gst_reldisp_class_init (GstRelDispClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstAggregatorClass *agg_class = GST_AGGREGATOR_CLASS (klass);
  GstVideoAggregatorClass *vagg_class = GST_VIDEO_AGGREGATOR_CLASS (klass);

  gobject_class->finalize = gst_reldisp_finalize;
  gobject_class->set_property = gst_reldisp_set_property;
  gobject_class->get_property = gst_reldisp_get_property;

  /**
   * GstRelDisp:threshold:
   *
   * Threshold on the filtered frame difference, in grey levels; 0 chooses
   * it automatically from the estimated sensor noise of each camera.
   */
  g_object_class_install_property (gobject_class, PROP_THRESHOLD,
      g_param_spec_int ("threshold", "Threshold",
          "Motion threshold on the filtered frame difference in grey levels "
          "(0 = automatic from the sensor noise)", 0, 255, DEFAULT_THRESHOLD,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:blur-sigma:
   *
   * Sigma of the Gaussian filter applied to the frame difference.
   */
  g_object_class_install_property (gobject_class, PROP_BLUR_SIGMA,
      g_param_spec_double ("blur-sigma", "Blur sigma",
          "Sigma in pixels of the Gaussian filter on the frame difference "
          "(0 = no filter)", 0.0, 20.0, DEFAULT_BLUR_SIGMA,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:min-pixels:
   *
   * A column (row) counts as moving only when it holds at least this many
   * moving pixels, so one noise pixel cannot move an extremity.
   */
  g_object_class_install_property (gobject_class, PROP_MIN_PIXELS,
      g_param_spec_uint ("min-pixels", "Minimum pixels",
          "Moving pixels a column or row needs to count as moving", 1,
          RELDISP_MAX_FRAME_SIDE, DEFAULT_MIN_PIXELS,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:border-margin:
   *
   * An extremity this close to the frame edge is not used: the object
   * probably continues outside the view.
   */
  g_object_class_install_property (gobject_class, PROP_BORDER_MARGIN,
      g_param_spec_uint ("border-margin", "Border margin",
          "Extremities within this many pixels of the frame edge are not "
          "used", 0, RELDISP_MAX_FRAME_SIDE, DEFAULT_BORDER_MARGIN,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:vertical-tolerance:
   *
   * How far apart (px) the two cameras' top and bottom extremities may be
   * for the motion to count as the same object.
   */
  g_object_class_install_property (gobject_class, PROP_VERTICAL_TOLERANCE,
      g_param_spec_double ("vertical-tolerance", "Vertical tolerance",
          "Largest difference in pixels between the cameras' top and bottom "
          "extremities for the same object", 0.0, RELDISP_MAX_FRAME_SIDE,
          DEFAULT_VERTICAL_TOLERANCE,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:noise-factor:
   *
   * With the automatic threshold: how many noise deviations above the noise
   * mean the threshold lies.
   */
  g_object_class_install_property (gobject_class, PROP_NOISE_FACTOR,
      g_param_spec_double ("noise-factor", "Noise factor",
          "Automatic threshold: noise deviations above the noise mean", 0.5,
          100.0, DEFAULT_NOISE_FACTOR,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:baseline:
   *
   * Distance between the two cameras in metres; with #GstRelDisp:hfov it
   * gives the distance in metres.
   */
  g_object_class_install_property (gobject_class, PROP_BASELINE,
      g_param_spec_double ("baseline", "Baseline",
          "Distance between the cameras in metres (0 = unknown)", 0.0, 1000.0,
          DEFAULT_BASELINE,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:hfov:
   *
   * Horizontal field of view of the cameras in degrees.
   */
  g_object_class_install_property (gobject_class, PROP_HFOV,
      g_param_spec_double ("hfov", "Horizontal field of view",
          "Horizontal field of view of the cameras in degrees (0 = unknown)",
          0.0, MAX_HFOV, DEFAULT_HFOV,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:disparity-offset:
   *
   * Added to every disparity: corrects slightly convergent (toed-in)
   * cameras, which shift every disparity by a constant.
   */
  g_object_class_install_property (gobject_class, PROP_DISPARITY_OFFSET,
      g_param_spec_double ("disparity-offset", "Disparity offset",
          "Pixels added to every disparity to correct convergent cameras",
          -RELDISP_MAX_FRAME_SIDE, RELDISP_MAX_FRAME_SIDE,
          DEFAULT_DISPARITY_OFFSET,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:output:
   *
   * What the source pad outputs; changing it while playing renegotiates.
   */
  g_object_class_install_property (gobject_class, PROP_OUTPUT,
      g_param_spec_enum ("output", "Output", "What to output",
          GST_TYPE_RELDISP_OUTPUT, DEFAULT_OUTPUT,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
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
          DEFAULT_ANNOTATE,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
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
          "Nanoseconds summarised by one message (0 = one per frame)", 0,
          G_MAXUINT64, DEFAULT_MESSAGE_INTERVAL,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:separate-objects:
   *
   * Split each camera's motion into separate moving regions, pair them
   * across the cameras and follow each object.  Off, all of a camera's
   * motion is one object, as in the paper.
   */
  g_object_class_install_property (gobject_class, PROP_SEPARATE_OBJECTS,
      g_param_spec_boolean ("separate-objects", "Separate objects",
          "Measure each moving object on its own (off: all motion is one "
          "object, as in the paper)", DEFAULT_SEPARATE_OBJECTS,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:max-objects:
   *
   * The most objects reported per frame, nearest first.
   */
  g_object_class_install_property (gobject_class, PROP_MAX_OBJECTS,
      g_param_spec_uint ("max-objects", "Maximum objects",
          "The most objects reported per frame, nearest first", 1,
          RELDISP_MAX_OBJECTS, DEFAULT_MAX_OBJECTS,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:min-area:
   *
   * A moving region needs at least this many moving pixels; smaller specks
   * (noise, a leaf) are dropped.
   */
  g_object_class_install_property (gobject_class, PROP_MIN_AREA,
      g_param_spec_uint ("min-area", "Minimum area",
          "Moving pixels a region needs to count as an object", 1,
          1 << 24, DEFAULT_MIN_AREA,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:merge-distance:
   *
   * Moving regions closer than this many pixels are one region (the parts
   * of one mover).
   */
  g_object_class_install_property (gobject_class, PROP_MERGE_DISTANCE,
      g_param_spec_uint ("merge-distance", "Merge distance",
          "Pixels within which moving regions are joined into one", 0, 256,
          DEFAULT_MERGE_DISTANCE,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:min-disparity:
   *
   * Two regions are paired only when their disparity (with
   * #GstRelDisp:disparity-offset) is at least this; negative values allow
   * for toed-in cameras.
   */
  g_object_class_install_property (gobject_class, PROP_MIN_DISPARITY,
      g_param_spec_double ("min-disparity", "Minimum disparity",
          "Smallest disparity (px) a pair of regions may have",
          -RELDISP_MAX_FRAME_SIDE, RELDISP_MAX_FRAME_SIDE,
          DEFAULT_MIN_DISPARITY,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:max-disparity:
   *
   * Two regions are paired only when their disparity is at most this
   * (0 = half the frame width).
   */
  g_object_class_install_property (gobject_class, PROP_MAX_DISPARITY,
      g_param_spec_double ("max-disparity", "Maximum disparity",
          "Largest disparity (px) a pair of regions may have "
          "(0 = half the frame width)", 0.0, RELDISP_MAX_FRAME_SIDE,
          DEFAULT_MAX_DISPARITY,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:vertical-offset:
   *
   * How many pixels lower the left picture lies than the right one
   * (misaligned cameras); pairing and the vertical checks allow for it.  The
   * messages' `vertical-offset-estimate` is a value to put here.
   */
  g_object_class_install_property (gobject_class, PROP_VERTICAL_OFFSET,
      g_param_spec_double ("vertical-offset", "Vertical offset",
          "Pixels the left picture lies lower than the right one",
          -RELDISP_MAX_FRAME_SIDE, RELDISP_MAX_FRAME_SIDE,
          DEFAULT_VERTICAL_OFFSET,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:distance-scale:
   *
   * f * B in pixel-metres: distance = distance-scale / (disparity +
   * disparity-offset).  0 takes it from #GstRelDisp:baseline and
   * #GstRelDisp:hfov.  Set by #GstRelDisp::calibrate.
   */
  g_object_class_install_property (gobject_class, PROP_DISTANCE_SCALE,
      g_param_spec_double ("distance-scale", "Distance scale",
          "Focal length times baseline in pixel-metres (0 = from baseline "
          "and hfov)", 0.0, 1e9, DEFAULT_DISTANCE_SCALE,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:smoothing:
   *
   * Smooths each object's disparity over time with a One-Euro filter: its
   * time constant when the object is still, in seconds (0 = off).  The
   * filter opens up as the disparity moves (#GstRelDisp:smoothing-beta),
   * so that a moving object is followed without lag.  `raw-disparity`
   * keeps the unsmoothed value.
   */
  g_object_class_install_property (gobject_class, PROP_SMOOTHING,
      g_param_spec_double ("smoothing", "Smoothing",
          "Time constant in seconds of the disparity smoothing at rest "
          "(0 = off)", 0.0, 60.0, DEFAULT_SMOOTHING,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

  /**
   * GstRelDisp:smoothing-beta:
   *
   * How fast the smoothing opens up with the speed of the disparity (Hz
   * per px/s, the One-Euro filter's beta).
   */
  g_object_class_install_property (gobject_class, PROP_SMOOTHING_BETA,
      g_param_spec_double ("smoothing-beta", "Smoothing beta",
          "How much the smoothing follows a changing disparity", 0.0, 100.0,
          DEFAULT_SMOOTHING_BETA,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          GST_PARAM_CONTROLLABLE | G_PARAM_STATIC_STRINGS));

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
  agg_class->start = GST_DEBUG_FUNCPTR (gst_reldisp_start);
  agg_class->stop = GST_DEBUG_FUNCPTR (gst_reldisp_stop);
  agg_class->flush = GST_DEBUG_FUNCPTR (gst_reldisp_flush);
  agg_class->propose_allocation =
      GST_DEBUG_FUNCPTR (gst_reldisp_propose_allocation);
  agg_class->fixate_src_caps = GST_DEBUG_FUNCPTR (gst_reldisp_fixate_src_caps);
  vagg_class->update_caps = GST_DEBUG_FUNCPTR (gst_reldisp_update_caps);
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

  s->threshold = DEFAULT_THRESHOLD;
  s->blur_sigma = DEFAULT_BLUR_SIGMA;
  s->min_pixels = DEFAULT_MIN_PIXELS;
  s->border_margin = DEFAULT_BORDER_MARGIN;
  s->vertical_tolerance = DEFAULT_VERTICAL_TOLERANCE;
  s->noise_factor = DEFAULT_NOISE_FACTOR;
  s->baseline = DEFAULT_BASELINE;
  s->hfov = DEFAULT_HFOV;
  s->disparity_offset = DEFAULT_DISPARITY_OFFSET;
  s->output = DEFAULT_OUTPUT;
  s->annotate = DEFAULT_ANNOTATE;
  s->post_messages = DEFAULT_POST_MESSAGES;
  s->message_interval = DEFAULT_MESSAGE_INTERVAL;
  s->separate_objects = DEFAULT_SEPARATE_OBJECTS;
  s->max_objects = DEFAULT_MAX_OBJECTS;
  s->min_area = DEFAULT_MIN_AREA;
  s->merge_distance = DEFAULT_MERGE_DISTANCE;
  s->min_disparity = DEFAULT_MIN_DISPARITY;
  s->max_disparity = DEFAULT_MAX_DISPARITY;
  s->vertical_offset = DEFAULT_VERTICAL_OFFSET;
  s->distance_scale = DEFAULT_DISTANCE_SCALE;
  s->smoothing = DEFAULT_SMOOTHING;
  s->smoothing_beta = DEFAULT_SMOOTHING_BETA;
  g_mutex_init (&self->analyzer_lock);

  self->pads[RELDISP_CAMERA_LEFT] = add_always_pad (self, "sink_left");
  self->pads[RELDISP_CAMERA_RIGHT] = add_always_pad (self, "sink_right");
}

/* Only once the core has forgotten the frames (reset or freed). */
static void
release_kept_frames (GstRelDispState * state)
{
  gint c;

  for (c = 0; c < 2; c++) {
    if (state->kept_mapped[c])
      gst_video_frame_unmap (&state->kept[c]);
    state->kept_mapped[c] = FALSE;
  }
}

/* The frame just given to the core for camera becomes the kept one; the
 * one before it is let go. */
static void
keep_frame (GstRelDispState * state, gint camera, GstVideoFrame * frame)
{
  if (state->kept_mapped[camera])
    gst_video_frame_unmap (&state->kept[camera]);
  state->kept[camera] = *frame;
  state->kept_mapped[camera] = TRUE;
  state->luma_slot[camera] ^= 1;
}

static void
free_state (GstRelDispState * state)
{
  gint c, slot;

  g_clear_pointer (&state->analyzer, reldisp_analyzer_free);
  release_kept_frames (state);
  for (c = 0; c < 2; c++) {
    for (slot = 0; slot < 2; slot++) {
      g_clear_pointer (&state->luma[c][slot], g_free);
      state->luma_size[c][slot] = 0;
    }
    g_clear_pointer (&state->mask[c], g_free);
    state->mask_size[c] = 0;
  }
}

static void
gst_reldisp_finalize (GObject * object)
{
  GstRelDisp *self = GST_RELDISP (object);

  free_state (&self->state);
  g_mutex_clear (&self->analyzer_lock);
  G_OBJECT_CLASS (parent_class)->finalize (object);
}

static void
gst_reldisp_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  GstRelDisp *self = GST_RELDISP (object);
  GstRelDispSettings *s = &self->settings;
  gboolean reconfigure = FALSE;

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_THRESHOLD:
      s->threshold = g_value_get_int (value);
      break;
    case PROP_BLUR_SIGMA:
      s->blur_sigma = g_value_get_double (value);
      break;
    case PROP_MIN_PIXELS:
      s->min_pixels = g_value_get_uint (value);
      break;
    case PROP_BORDER_MARGIN:
      s->border_margin = g_value_get_uint (value);
      break;
    case PROP_VERTICAL_TOLERANCE:
      s->vertical_tolerance = g_value_get_double (value);
      break;
    case PROP_NOISE_FACTOR:
      s->noise_factor = g_value_get_double (value);
      break;
    case PROP_BASELINE:
      s->baseline = g_value_get_double (value);
      break;
    case PROP_HFOV:
      s->hfov = g_value_get_double (value);
      break;
    case PROP_DISPARITY_OFFSET:
      s->disparity_offset = g_value_get_double (value);
      break;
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
    case PROP_SEPARATE_OBJECTS:
      s->separate_objects = g_value_get_boolean (value);
      break;
    case PROP_MAX_OBJECTS:
      s->max_objects = g_value_get_uint (value);
      break;
    case PROP_MIN_AREA:
      s->min_area = g_value_get_uint (value);
      break;
    case PROP_MERGE_DISTANCE:
      s->merge_distance = g_value_get_uint (value);
      break;
    case PROP_MIN_DISPARITY:
      s->min_disparity = g_value_get_double (value);
      break;
    case PROP_MAX_DISPARITY:
      s->max_disparity = g_value_get_double (value);
      break;
    case PROP_VERTICAL_OFFSET:
      s->vertical_offset = g_value_get_double (value);
      break;
    case PROP_DISTANCE_SCALE:
      s->distance_scale = g_value_get_double (value);
      break;
    case PROP_SMOOTHING:
      s->smoothing = g_value_get_double (value);
      break;
    case PROP_SMOOTHING_BETA:
      s->smoothing_beta = g_value_get_double (value);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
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
  switch (prop_id) {
    case PROP_THRESHOLD:
      g_value_set_int (value, s->threshold);
      break;
    case PROP_BLUR_SIGMA:
      g_value_set_double (value, s->blur_sigma);
      break;
    case PROP_MIN_PIXELS:
      g_value_set_uint (value, s->min_pixels);
      break;
    case PROP_BORDER_MARGIN:
      g_value_set_uint (value, s->border_margin);
      break;
    case PROP_VERTICAL_TOLERANCE:
      g_value_set_double (value, s->vertical_tolerance);
      break;
    case PROP_NOISE_FACTOR:
      g_value_set_double (value, s->noise_factor);
      break;
    case PROP_BASELINE:
      g_value_set_double (value, s->baseline);
      break;
    case PROP_HFOV:
      g_value_set_double (value, s->hfov);
      break;
    case PROP_DISPARITY_OFFSET:
      g_value_set_double (value, s->disparity_offset);
      break;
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
    case PROP_SEPARATE_OBJECTS:
      g_value_set_boolean (value, s->separate_objects);
      break;
    case PROP_MAX_OBJECTS:
      g_value_set_uint (value, s->max_objects);
      break;
    case PROP_MIN_AREA:
      g_value_set_uint (value, s->min_area);
      break;
    case PROP_MERGE_DISTANCE:
      g_value_set_uint (value, s->merge_distance);
      break;
    case PROP_MIN_DISPARITY:
      g_value_set_double (value, s->min_disparity);
      break;
    case PROP_MAX_DISPARITY:
      g_value_set_double (value, s->max_disparity);
      break;
    case PROP_VERTICAL_OFFSET:
      g_value_set_double (value, s->vertical_offset);
      break;
    case PROP_DISTANCE_SCALE:
      g_value_set_double (value, s->distance_scale);
      break;
    case PROP_SMOOTHING:
      g_value_set_double (value, s->smoothing);
      break;
    case PROP_SMOOTHING_BETA:
      g_value_set_double (value, s->smoothing_beta);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
reset_summary (GstRelDispSummary * summary)
{
  memset (summary, 0, sizeof (*summary));
  summary->first_pts = GST_CLOCK_TIME_NONE;
  summary->first_running_time = GST_CLOCK_TIME_NONE;
  summary->end_pts = GST_CLOCK_TIME_NONE;
}

static void
reset_stream_state (GstRelDispState * state)
{
  gint c;

  if (state->analyzer)
    reldisp_analyzer_reset (state->analyzer);
  release_kept_frames (state);
  for (c = 0; c < 2; c++) {
    state->last_buffer[c] = NULL;
    state->last_pts[c] = GST_CLOCK_TIME_NONE;
  }
  reset_summary (&state->summary);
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
  free_state (&self->state);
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
  return GST_AGGREGATOR_CLASS (parent_class)->start (agg);
}

static gboolean
gst_reldisp_stop (GstAggregator * agg)
{
  GstRelDisp *self = GST_RELDISP (agg);
  gboolean ret = GST_AGGREGATOR_CLASS (parent_class)->stop (agg);

  g_mutex_lock (&self->analyzer_lock);
  free_state (&self->state);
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

/* The two pads' negotiated sizes; FALSE when either is not known yet. */
static gboolean
get_input_sizes (GstRelDisp * self, gint widths[2], gint heights[2])
{
  gint c;
  gboolean known = TRUE;

  GST_OBJECT_LOCK (self);
  for (c = 0; c < 2; c++) {
    GstVideoInfo *info = &self->pads[c]->info;

    widths[c] = info->finfo ? GST_VIDEO_INFO_WIDTH (info) : 0;
    heights[c] = info->finfo ? GST_VIDEO_INFO_HEIGHT (info) : 0;
    known = known && widths[c] > 0 && heights[c] > 0;
  }
  GST_OBJECT_UNLOCK (self);
  return known;
}

/* The sizes of the caps the two pads last received (what upstream will send
 * from now on); FALSE when either has none yet. */
static gboolean
get_negotiated_sizes (GstRelDisp * self, gint widths[2], gint heights[2])
{
  gboolean known = TRUE;
  gint c;

  for (c = 0; c < 2; c++) {
    GstCaps *caps = gst_pad_get_current_caps (GST_PAD (self->pads[c]));
    GstVideoInfo info;

    widths[c] = heights[c] = 0;
    if (caps && gst_video_info_from_caps (&info, caps)) {
      widths[c] = GST_VIDEO_INFO_WIDTH (&info);
      heights[c] = GST_VIDEO_INFO_HEIGHT (&info);
    }
    known = known && widths[c] > 0;
    if (caps)
      gst_caps_unref (caps);
  }
  return known;
}

static void
post_size_mismatch (GstRelDisp * self, const gchar * where, gint widths[2],
    gint heights[2])
{
  GST_ELEMENT_ERROR (self, CORE, NEGOTIATION,
      ("The two cameras have different frame sizes: left %dx%d, right %dx%d. "
          "Add videoscale (and a capsfilter with one size) before reldisp so "
          "that both are the same.", widths[0], heights[0], widths[1],
          heights[1]),
      ("%s: sink_left is %dx%d but sink_right is %dx%d", where, widths[0],
          heights[0], widths[1], heights[1]));
}

static GstCaps *
gst_reldisp_update_caps (GstVideoAggregator * vagg, GstCaps * caps)
{
  GstRelDisp *self = GST_RELDISP (vagg);
  gint widths[2], heights[2];

  /* Judged on the negotiated caps, not on the buffers in use: when both
   * cameras change size, one pad's new buffer arrives before the other's. */
  if (get_negotiated_sizes (self, widths, heights) &&
      (widths[0] != widths[1] || heights[0] != heights[1])) {
    post_size_mismatch (self, "update_caps", widths, heights);
    return NULL;
  }
  return GST_VIDEO_AGGREGATOR_CLASS (parent_class)->update_caps (vagg, caps);
}

static GstCaps *
gst_reldisp_fixate_src_caps (GstAggregator * agg, GstCaps * caps)
{
  GstRelDisp *self = GST_RELDISP (agg);
  gint widths[2], heights[2];
  gint width, height, views, c;
  gint best_fps_n = 0, best_fps_d = 1;
  gdouble best_fps = 0.0;
  GstRelDispOutput output;
  GstStructure *s;

  get_input_sizes (self, widths, heights);
  width = widths[0] > 0 ? widths[0] : widths[1];
  height = heights[0] > 0 ? heights[0] : heights[1];

  GST_OBJECT_LOCK (self);
  output = self->settings.output;
  for (c = 0; c < 2; c++) {
    GstVideoInfo *info = &self->pads[c]->info;
    gdouble fps = 0.0;

    if (!info->finfo || GST_VIDEO_INFO_FPS_D (info) == 0)
      continue;
    gst_util_fraction_to_double (GST_VIDEO_INFO_FPS_N (info),
        GST_VIDEO_INFO_FPS_D (info), &fps);
    if (fps > best_fps) {
      best_fps = fps;
      best_fps_n = GST_VIDEO_INFO_FPS_N (info);
      best_fps_d = GST_VIDEO_INFO_FPS_D (info);
    }
  }
  GST_OBJECT_UNLOCK (self);

  if (best_fps_n <= 0) {
    best_fps_n = 25;
    best_fps_d = 1;
  }
  views = (output == GST_RELDISP_OUTPUT_SIDE_BY_SIDE ||
      output == GST_RELDISP_OUTPUT_MOTION) ? 2 : 1;

  caps = gst_caps_make_writable (caps);
  s = gst_caps_get_structure (caps, 0);
  if (width > 0 && height > 0) {
    gst_structure_fixate_field_nearest_int (s, "width", width * views);
    gst_structure_fixate_field_nearest_int (s, "height", height);
  }
  gst_structure_fixate_field_nearest_fraction (s, "framerate", best_fps_n,
      best_fps_d);
  if (gst_structure_has_field (s, "pixel-aspect-ratio"))
    gst_structure_fixate_field_nearest_fraction (s, "pixel-aspect-ratio", 1, 1);
  return gst_caps_fixate (caps);
}

/* ------------------------------------------------------------------------ */
/* Reading luma and describing frames for the core                          */

static gboolean
ensure_scratch (guint8 ** data, gsize * size, gsize needed)
{
  if (*size >= needed)
    return TRUE;
  g_free (*data);
  *data = g_try_malloc (needed);
  *size = *data ? needed : 0;
  return *data != NULL;
}

/* The luma plane of a mapped input frame: in place where the format has a
 * Y plane, otherwise extracted into scratch.  Returns FALSE when out of
 * memory. */
static gboolean
luma_of_frame (GstRelDispState * state, gint camera, GstVideoFrame * frame,
    ReldispPlane * plane)
{
  const GstVideoFormatInfo *finfo = frame->info.finfo;
  gint width = GST_VIDEO_FRAME_WIDTH (frame);
  gint height = GST_VIDEO_FRAME_HEIGHT (frame);
  gint pstride = GST_VIDEO_FRAME_COMP_PSTRIDE (frame, 0);
  gint x, y, slot;
  guint8 *dst;

  plane->width = width;
  plane->height = height;

  if (!GST_VIDEO_FORMAT_INFO_IS_RGB (finfo) && pstride == 1) {
    plane->data = GST_VIDEO_FRAME_COMP_DATA (frame, 0);
    plane->stride = GST_VIDEO_FRAME_COMP_STRIDE (frame, 0);
    return TRUE;
  }

  slot = state->luma_slot[camera];
  if (!ensure_scratch (&state->luma[camera][slot],
          &state->luma_size[camera][slot], (gsize) width * height))
    return FALSE;
  dst = state->luma[camera][slot];

  if (!GST_VIDEO_FORMAT_INFO_IS_RGB (finfo)) {
    /* Packed YUV (YUY2, UYVY): every pstride-th byte is Y. */
    const guint8 *src = GST_VIDEO_FRAME_COMP_DATA (frame, 0);
    gint stride = GST_VIDEO_FRAME_COMP_STRIDE (frame, 0);

    for (y = 0; y < height; y++) {
      const guint8 *s = src + (gsize) y * stride;
      guint8 *d = dst + (gsize) y * width;

      for (x = 0; x < width; x++)
        d[x] = s[x * pstride];
    }
  } else {
    const guint8 *r = GST_VIDEO_FRAME_COMP_DATA (frame, GST_VIDEO_COMP_R);
    const guint8 *g = GST_VIDEO_FRAME_COMP_DATA (frame, GST_VIDEO_COMP_G);
    const guint8 *b = GST_VIDEO_FRAME_COMP_DATA (frame, GST_VIDEO_COMP_B);
    gint stride = GST_VIDEO_FRAME_COMP_STRIDE (frame, 0);

    /* BT.601 luma weights in 8-bit fixed point. */
    for (y = 0; y < height; y++) {
      gsize row = (gsize) y * stride;
      guint8 *d = dst + (gsize) y * width;

      for (x = 0; x < width; x++) {
        gsize i = row + (gsize) x * pstride;

        d[x] = (77 * r[i] + 150 * g[i] + 29 * b[i] + 128) >> 8;
      }
    }
  }
  plane->data = dst;
  plane->stride = width;
  return TRUE;
}

static ReldispChannel
channel_of_component (const GstVideoFormatInfo * finfo, gint comp)
{
  if (GST_VIDEO_FORMAT_INFO_IS_RGB (finfo)) {
    static const ReldispChannel rgb[] = { RELDISP_CHANNEL_R, RELDISP_CHANNEL_G,
      RELDISP_CHANNEL_B, RELDISP_CHANNEL_A
    };
    return rgb[comp];
  } else {
    static const ReldispChannel yuv[] = { RELDISP_CHANNEL_Y, RELDISP_CHANNEL_U,
      RELDISP_CHANNEL_V, RELDISP_CHANNEL_A
    };
    return yuv[comp];
  }
}

/* Describes a mapped output frame plane by plane for the canvas. */
static void
canvas_of_frame (GstVideoFrame * frame, ReldispCanvas * canvas)
{
  const GstVideoFormatInfo *finfo = frame->info.finfo;
  guint comp, p;

  memset (canvas, 0, sizeof (*canvas));
  canvas->width = GST_VIDEO_FRAME_WIDTH (frame);
  canvas->height = GST_VIDEO_FRAME_HEIGHT (frame);
  canvas->n_planes = GST_VIDEO_FRAME_N_PLANES (frame);
  for (p = 0; p < (guint) canvas->n_planes; p++) {
    canvas->planes[p].data = GST_VIDEO_FRAME_PLANE_DATA (frame, p);
    canvas->planes[p].stride = GST_VIDEO_FRAME_PLANE_STRIDE (frame, p);
  }
  for (comp = 0; comp < GST_VIDEO_FORMAT_INFO_N_COMPONENTS (finfo); comp++) {
    ReldispCanvasPlane *plane =
        &canvas->planes[GST_VIDEO_FORMAT_INFO_PLANE (finfo, comp)];
    gint offset = GST_VIDEO_FORMAT_INFO_POFFSET (finfo, comp);

    plane->sample_size = GST_VIDEO_FORMAT_INFO_PSTRIDE (finfo, comp);
    plane->shift_x = GST_VIDEO_FORMAT_INFO_W_SUB (finfo, comp);
    plane->shift_y = GST_VIDEO_FORMAT_INFO_H_SUB (finfo, comp);
    if (offset >= 0 && offset < 4)
      plane->channels[offset] = channel_of_component (finfo, comp);
  }
}

/* Copies a view (a frame in the output format, the size of one camera) into
 * the output frame at column x_offset. */
static void
copy_view (GstVideoFrame * out, GstVideoFrame * view, gint x_offset)
{
  const GstVideoFormatInfo *finfo = out->info.finfo;
  guint p, comp;

  for (p = 0; p < GST_VIDEO_FRAME_N_PLANES (out); p++) {
    gint first = -1;
    gint pstride, rows, row_bytes, dst_x, out_row_bytes, y;
    const guint8 *src;
    guint8 *dst;
    gint src_stride, dst_stride;

    for (comp = 0; comp < GST_VIDEO_FORMAT_INFO_N_COMPONENTS (finfo); comp++) {
      if (GST_VIDEO_FORMAT_INFO_PLANE (finfo, comp) == p) {
        first = comp;
        break;
      }
    }
    if (first < 0)
      continue;
    pstride = GST_VIDEO_FORMAT_INFO_PSTRIDE (finfo, first);
    rows = MIN (GST_VIDEO_FRAME_COMP_HEIGHT (view, first),
        GST_VIDEO_FRAME_COMP_HEIGHT (out, first));
    row_bytes = GST_VIDEO_FRAME_COMP_WIDTH (view, first) * pstride;
    dst_x = GST_VIDEO_SUB_SCALE (GST_VIDEO_FORMAT_INFO_W_SUB (finfo, first),
        x_offset) * pstride;
    out_row_bytes = GST_VIDEO_FRAME_COMP_WIDTH (out, first) * pstride;
    row_bytes = MIN (row_bytes, out_row_bytes - dst_x);
    if (row_bytes <= 0)
      continue;

    src = GST_VIDEO_FRAME_PLANE_DATA (view, p);
    dst = GST_VIDEO_FRAME_PLANE_DATA (out, p);
    src_stride = GST_VIDEO_FRAME_PLANE_STRIDE (view, p);
    dst_stride = GST_VIDEO_FRAME_PLANE_STRIDE (out, p);
    for (y = 0; y < rows; y++)
      memcpy (dst + (gsize) y * dst_stride + dst_x,
          src + (gsize) y * src_stride, row_bytes);
  }
}

/* ------------------------------------------------------------------------ */
/* Results: messages, metas, annotation                                     */

static void
set_box (GstStructure * s, const gchar * field, const ReldispCameraMotion * m)
{
  GValue array = G_VALUE_INIT;
  GValue v = G_VALUE_INIT;
  const gdouble box[4] = { m->x0, m->y0, m->x1, m->y1 };
  gint i;

  gst_value_array_init (&array, 4);
  g_value_init (&v, G_TYPE_DOUBLE);
  for (i = 0; i < 4; i++) {
    g_value_set_double (&v, box[i]);
    gst_value_array_append_value (&array, &v);
  }
  gst_structure_take_value (s, field, &array);
  g_value_unset (&v);
}

typedef struct
{
  GstClockTime timestamp;
  GstClockTime stream_time;
  GstClockTime running_time;
  GstClockTime duration;
} FrameTimes;

/* An object's box in one camera, or the camera's whole motion when there is
 * no object. */
static const ReldispCameraMotion *
box_of (const ReldispResult * result, const ReldispObject * o, gint camera)
{
  if (o)
    return camera == RELDISP_CAMERA_LEFT ? &o->left : &o->right;
  return &result->cameras[camera];
}

static GstStructure *
structure_of_object (const ReldispObject * o, gboolean has_distance)
{
  GstStructure *s = gst_structure_new ("object",
      "id", G_TYPE_UINT, o->id,
      "age", G_TYPE_UINT, o->age,
      "valid", G_TYPE_BOOLEAN, o->valid != 0,
      "disparity", G_TYPE_DOUBLE, o->valid ? o->disparity : 0.0,
      "raw-disparity", G_TYPE_DOUBLE, o->valid ? o->raw_disparity : 0.0,
      "leftmost-valid", G_TYPE_BOOLEAN, o->leftmost_valid != 0,
      "rightmost-valid", G_TYPE_BOOLEAN, o->rightmost_valid != 0,
      "leftmost-disparity", G_TYPE_DOUBLE, o->leftmost_disparity,
      "rightmost-disparity", G_TYPE_DOUBLE, o->rightmost_disparity,
      "relative-distance", G_TYPE_DOUBLE,
      o->valid ? o->relative_distance : INFINITY,
      "vertical-offset", G_TYPE_DOUBLE, o->vertical_offset, NULL);

  if (has_distance)
    gst_structure_set (s, "distance", G_TYPE_DOUBLE,
        o->valid ? o->distance : INFINITY, NULL);
  set_box (s, "left-box", &o->left);
  set_box (s, "right-box", &o->right);
  return s;
}

/* The structure shared by the element message and the custom meta. */
static GstStructure *
structure_of_result (const ReldispResult * result, const FrameTimes * times,
    gboolean has_distance)
{
  const ReldispObject *o = result->n_objects > 0 ? &result->objects[0] : NULL;
  const ReldispCameraMotion *left = &result->cameras[RELDISP_CAMERA_LEFT];
  const ReldispCameraMotion *right = &result->cameras[RELDISP_CAMERA_RIGHT];
  const ReldispAlignment *alignment = &result->alignment;
  gboolean valid = o && o->valid;
  gdouble relative = INFINITY, distance = INFINITY;
  GValue objects = G_VALUE_INIT;
  guint unmatched[2] = { 0, 0 };
  GstStructure *s;
  guint i;
  gint c;

  if (o) {
    relative = o->relative_distance;
    distance = o->distance;
  }
  for (c = 0; c < 2; c++)
    for (i = 0; i < result->n_regions[c]; i++)
      unmatched[c] += result->regions[c][i].object < 0;

  s = gst_structure_new ("reldisp",
      "timestamp", G_TYPE_UINT64, times->timestamp,
      "stream-time", G_TYPE_UINT64, times->stream_time,
      "running-time", G_TYPE_UINT64, times->running_time,
      "duration", G_TYPE_UINT64, times->duration,
      "valid", G_TYPE_BOOLEAN, valid,
      "id", G_TYPE_UINT, o ? o->id : 0,
      "disparity", G_TYPE_DOUBLE, valid ? o->disparity : 0.0,
      "raw-disparity", G_TYPE_DOUBLE, valid ? o->raw_disparity : 0.0,
      "leftmost-valid", G_TYPE_BOOLEAN, o && o->leftmost_valid,
      "rightmost-valid", G_TYPE_BOOLEAN, o && o->rightmost_valid,
      "leftmost-disparity", G_TYPE_DOUBLE, o ? o->leftmost_disparity : 0.0,
      "rightmost-disparity", G_TYPE_DOUBLE, o ? o->rightmost_disparity : 0.0,
      "relative-distance", G_TYPE_DOUBLE, valid ? relative : INFINITY,
      "vertical-offset", G_TYPE_DOUBLE, o ? o->vertical_offset : 0.0,
      "left-motion", G_TYPE_BOOLEAN, left->motion != 0,
      "right-motion", G_TYPE_BOOLEAN, right->motion != 0,
      "state", G_TYPE_STRING, reldisp_frame_state_to_string (result->state),
      "brightness-change", G_TYPE_BOOLEAN, left->brightness_change ||
      right->brightness_change,
      "left-brightness-gain", G_TYPE_DOUBLE, left->brightness_gain,
      "right-brightness-gain", G_TYPE_DOUBLE, right->brightness_gain,
      "left-unmatched", G_TYPE_UINT, unmatched[RELDISP_CAMERA_LEFT],
      "right-unmatched", G_TYPE_UINT, unmatched[RELDISP_CAMERA_RIGHT], NULL);
  if (has_distance)
    gst_structure_set (s, "distance", G_TYPE_DOUBLE,
        valid ? distance : INFINITY, NULL);
  if (left->motion)
    set_box (s, "left-box", box_of (result, o, RELDISP_CAMERA_LEFT));
  if (right->motion)
    set_box (s, "right-box", box_of (result, o, RELDISP_CAMERA_RIGHT));
  if (alignment->vertical_offset_known)
    gst_structure_set (s, "vertical-offset-estimate", G_TYPE_DOUBLE,
        alignment->vertical_offset, NULL);
  if (alignment->far_known)
    gst_structure_set (s, "far-disparity", G_TYPE_DOUBLE,
        alignment->far_disparity, NULL);

  g_value_init (&objects, GST_TYPE_LIST);
  for (i = 0; i < result->n_objects; i++) {
    GValue v = G_VALUE_INIT;

    g_value_init (&v, GST_TYPE_STRUCTURE);
    g_value_take_boxed (&v, structure_of_object (&result->objects[i],
            has_distance));
    gst_value_list_append_and_take_value (&objects, &v);
  }
  gst_structure_take_value (s, "objects", &objects);
  return s;
}

static void
accumulate_summary (GstRelDispSummary * sum, const ReldispResult * result,
    const FrameTimes * times)
{
  const ReldispObject *o = result->n_objects > 0 ? &result->objects[0] : NULL;
  gint c;

  if (sum->frames == 0) {
    sum->first_pts = times->timestamp;
    sum->first_running_time = times->running_time;
  }
  sum->frames++;
  if (GST_CLOCK_TIME_IS_VALID (times->timestamp))
    sum->end_pts = times->timestamp +
        (GST_CLOCK_TIME_IS_VALID (times->duration) ? times->duration : 0);
  sum->width = result->width;
  if (result->cameras[0].brightness_change ||
      result->cameras[1].brightness_change)
    sum->brightness_changes++;
  for (c = 0; c < 2; c++) {
    const ReldispCameraMotion *m = &result->cameras[c];

    if (m->motion) {
      sum->have_box[c] = TRUE;
      sum->box[c][0] = m->x0;
      sum->box[c][1] = m->y0;
      sum->box[c][2] = m->x1;
      sum->box[c][3] = m->y1;
    }
  }
  if (!o)
    return;
  if (o->valid) {
    sum->valid_frames++;
    sum->disparity_sum += o->disparity;
    sum->offset_count++;
    sum->offset_sum += o->vertical_offset;
  }
  if (o->leftmost_valid) {
    sum->leftmost_count++;
    sum->leftmost_sum += o->leftmost_disparity;
  }
  if (o->rightmost_valid) {
    sum->rightmost_count++;
    sum->rightmost_sum += o->rightmost_disparity;
  }
}

static GstStructure *
structure_of_summary (const GstRelDispSummary * sum,
    const ReldispParams * params, GstClockTime stream_time)
{
  gboolean valid = sum->valid_frames > 0;
  gdouble disparity = valid ? sum->disparity_sum / sum->valid_frames : 0.0;
  gdouble relative = INFINITY, distance = INFINITY;
  gboolean has_distance;
  GstClockTime duration = GST_CLOCK_TIME_NONE;
  GstStructure *s;
  gint c;

  has_distance = reldisp_distance_from_disparity (params, sum->width,
      disparity, &relative, &distance);
  if (GST_CLOCK_TIME_IS_VALID (sum->first_pts) &&
      GST_CLOCK_TIME_IS_VALID (sum->end_pts))
    duration = sum->end_pts - sum->first_pts;

  s = gst_structure_new ("reldisp",
      "timestamp", G_TYPE_UINT64, sum->first_pts,
      "stream-time", G_TYPE_UINT64, stream_time,
      "running-time", G_TYPE_UINT64, sum->first_running_time,
      "duration", G_TYPE_UINT64, duration,
      "valid", G_TYPE_BOOLEAN, valid,
      "disparity", G_TYPE_DOUBLE, disparity,
      "leftmost-valid", G_TYPE_BOOLEAN, sum->leftmost_count > 0,
      "rightmost-valid", G_TYPE_BOOLEAN, sum->rightmost_count > 0,
      "leftmost-disparity", G_TYPE_DOUBLE, sum->leftmost_count ?
      sum->leftmost_sum / sum->leftmost_count : 0.0,
      "rightmost-disparity", G_TYPE_DOUBLE, sum->rightmost_count ?
      sum->rightmost_sum / sum->rightmost_count : 0.0,
      "relative-distance", G_TYPE_DOUBLE, valid ? relative : INFINITY,
      "vertical-offset", G_TYPE_DOUBLE, sum->offset_count ?
      sum->offset_sum / sum->offset_count : 0.0,
      "left-motion", G_TYPE_BOOLEAN, sum->have_box[0],
      "right-motion", G_TYPE_BOOLEAN, sum->have_box[1],
      "state", G_TYPE_STRING, "summary",
      "brightness-change", G_TYPE_BOOLEAN, sum->brightness_changes > 0,
      "frames", G_TYPE_UINT, sum->frames,
      "valid-frames", G_TYPE_UINT, sum->valid_frames, NULL);
  if (has_distance)
    gst_structure_set (s, "distance", G_TYPE_DOUBLE,
        valid ? distance : INFINITY, NULL);
  for (c = 0; c < 2; c++) {
    if (sum->have_box[c]) {
      ReldispCameraMotion m = { 0 };

      m.x0 = sum->box[c][0];
      m.y0 = sum->box[c][1];
      m.x1 = sum->box[c][2];
      m.y1 = sum->box[c][3];
      set_box (s, c == 0 ? "left-box" : "right-box", &m);
    }
  }
  return s;
}

/* Where each camera's view sits in the output picture; -1 when absent. */
static void
view_offsets (GstRelDispOutput output, gint width, gint offsets[2])
{
  switch (output) {
    case GST_RELDISP_OUTPUT_LEFT:
      offsets[0] = 0;
      offsets[1] = -1;
      break;
    case GST_RELDISP_OUTPUT_RIGHT:
      offsets[0] = -1;
      offsets[1] = 0;
      break;
    case GST_RELDISP_OUTPUT_SIDE_BY_SIDE:
    case GST_RELDISP_OUTPUT_MOTION:
    default:
      offsets[0] = 0;
      offsets[1] = width;
      break;
  }
}

static gboolean
copy_field (GQuark field, const GValue * value, gpointer user_data)
{
  gst_structure_id_set_value (user_data, field, value);
  return TRUE;
}

static void
copy_box (const ReldispCameraMotion * m, gdouble box[4])
{
  box[0] = m->x0;
  box[1] = m->y0;
  box[2] = m->x1;
  box[3] = m->y1;
}

static void
object_of_result (const ReldispObject * o, gboolean has_distance,
    GstRelDispObject * out)
{
  out->id = o->id;
  out->age = o->age;
  out->valid = o->valid;
  out->disparity = o->valid ? o->disparity : 0.0;
  out->raw_disparity = o->valid ? o->raw_disparity : 0.0;
  out->leftmost_valid = o->leftmost_valid;
  out->rightmost_valid = o->rightmost_valid;
  out->leftmost_disparity = o->leftmost_disparity;
  out->rightmost_disparity = o->rightmost_disparity;
  out->relative_distance = o->valid ? o->relative_distance : INFINITY;
  out->distance = has_distance && o->valid ? o->distance : INFINITY;
  out->vertical_offset = o->vertical_offset;
  copy_box (&o->left, out->left_box);
  copy_box (&o->right, out->right_box);
}

static void
attach_metas (GstBuffer * outbuf, const ReldispResult * result,
    const gint offsets[2], gboolean has_distance, GstStructure * mirror)
{
  GstRelDispMeta *meta = gst_buffer_add_reldisp_meta (outbuf);
  const ReldispObject *o = result->n_objects > 0 ? &result->objects[0] : NULL;
  GstCustomMeta *custom;
  guint i;
  gint c;

  if (meta) {
    meta->brightness_change =
        result->cameras[RELDISP_CAMERA_LEFT].brightness_change ||
        result->cameras[RELDISP_CAMERA_RIGHT].brightness_change;
    meta->camera_width = result->width;
    meta->camera_height = result->height;
    meta->has_distance = has_distance;
    meta->relative_distance = INFINITY;
    meta->distance = INFINITY;
    if (o) {
      meta->valid = o->valid;
      meta->disparity = o->valid ? o->disparity : 0.0;
      meta->leftmost_valid = o->leftmost_valid;
      meta->rightmost_valid = o->rightmost_valid;
      meta->leftmost_disparity = o->leftmost_disparity;
      meta->rightmost_disparity = o->rightmost_disparity;
      meta->vertical_offset = o->vertical_offset;
      if (o->valid) {
        meta->relative_distance = o->relative_distance;
        meta->distance = o->distance;
      }
    }
    meta->n_objects = MIN (result->n_objects, GST_RELDISP_MAX_OBJECTS);
    for (i = 0; i < meta->n_objects; i++)
      object_of_result (&result->objects[i], has_distance, &meta->objects[i]);
    meta->vertical_offset_known = result->alignment.vertical_offset_known;
    meta->vertical_offset_estimate = result->alignment.vertical_offset;
    meta->far_known = result->alignment.far_known;
    meta->far_disparity = result->alignment.far_disparity;
    for (c = 0; c < 2; c++) {
      const ReldispCameraMotion *m = box_of (result, o, c);
      gdouble *box = c == 0 ? meta->left_box : meta->right_box;
      gdouble *frame_box = c == 0 ? meta->left_frame_box :
          meta->right_frame_box;

      if (c == 0)
        meta->left_motion = result->cameras[c].motion;
      else
        meta->right_motion = result->cameras[c].motion;
      if (!result->cameras[c].motion)
        continue;
      box[0] = m->x0;
      box[1] = m->y0;
      box[2] = m->x1;
      box[3] = m->y1;
      if (offsets[c] >= 0) {
        frame_box[0] = m->x0 + offsets[c];
        frame_box[1] = m->y0;
        frame_box[2] = m->x1 + offsets[c];
        frame_box[3] = m->y1;
      }
    }
  }

  for (c = 0; c < 2; c++) {
    const ReldispCameraMotion *m = box_of (result, o, c);
    GstVideoRegionOfInterestMeta *roi;
    guint x, y, w, h;

    if (!result->cameras[c].motion || offsets[c] < 0)
      continue;
    x = (guint) floor (m->x0) + offsets[c];
    y = (guint) floor (m->y0);
    w = (guint) ceil (m->x1) - (guint) floor (m->x0);
    h = (guint) ceil (m->y1) - (guint) floor (m->y0);
    roi = gst_buffer_add_video_region_of_interest_meta (outbuf,
        c == 0 ? "reldisp-left" : "reldisp-right", x, y, w, h);
    if (roi && o)
      gst_video_region_of_interest_meta_add_param (roi,
          gst_structure_new ("reldisp", "valid", G_TYPE_BOOLEAN, o->valid,
              "disparity", G_TYPE_DOUBLE, o->disparity, NULL));
  }

  custom = gst_buffer_add_custom_meta (outbuf, GST_RELDISP_CUSTOM_META_NAME);
  if (custom) {
    GstStructure *s = gst_custom_meta_get_structure (custom);

    gst_structure_set_name (s, "reldisp");
    gst_structure_foreach (mirror, copy_field, s);
  }
}

#define COLOUR_VALID 0x30ff30
#define COLOUR_INVALID 0xff3030
#define COLOUR_BOX 0xffd000
#define COLOUR_TEXT 0xffffff
#define COLOUR_BACKING 0x000000

/* One colour per object id, bright enough on any picture. */
static guint32
colour_of_id (guint id)
{
  static const guint32 palette[] = {
    0x00c8ff, 0xff8c00, 0xd24bff, 0x00e08c, 0xff4b8c, 0x8cb4ff, 0xe6e600,
    0x4bffff
  };
  return palette[id % G_N_ELEMENTS (palette)];
}

static void
annotate_view (const ReldispCanvas * canvas, const ReldispResult * result,
    gint camera, gint x_offset, gboolean has_distance)
{
  const ReldispCameraMotion *m = &result->cameras[camera];
  const ReldispObject *o = result->n_objects > 0 ? &result->objects[0] : NULL;
  const ReldispAlignment *alignment = &result->alignment;
  gint height = result->height;
  gint thickness = MAX (1, height / 240);
  gdouble scale = MAX (0.35, height / 960.0);
  gint line_height = (gint) (24 * scale) + 4;
  const gchar *name = camera == 0 ? "L" : "R";
  gchar label[128];
  guint i;

  if (m->motion && result->n_objects == 0) {
    /* Motion, but nothing both cameras agree on: the camera's box alone. */
    reldisp_canvas_rectangle (canvas, x_offset + m->x0, m->y0,
        x_offset + m->x1, m->y1, COLOUR_BOX, thickness);
  }
  /* Farthest first, so that the nearest object is drawn on top. */
  for (i = result->n_objects; i-- > 0;) {
    const ReldispObject *object = &result->objects[i];
    const ReldispCameraMotion *b = camera == 0 ? &object->left :
        &object->right;
    guint32 colour = colour_of_id (object->id);

    reldisp_canvas_rectangle (canvas, x_offset + b->x0, b->y0,
        x_offset + b->x1, b->y1, colour, thickness);
    if (i == 0) {
      /* The nearest object's extremities across the picture (the paper's
       * Figure 2): green where the pair was measured. */
      reldisp_canvas_line (canvas, x_offset + b->x0, 0, x_offset + b->x0,
          height, object->leftmost_valid ? COLOUR_VALID : COLOUR_INVALID,
          thickness);
      reldisp_canvas_line (canvas, x_offset + b->x1, 0, x_offset + b->x1,
          height, object->rightmost_valid ? COLOUR_VALID : COLOUR_INVALID,
          thickness);
    }
    if (!object->valid)
      g_snprintf (label, sizeof (label), "#%u", object->id);
    else if (has_distance && isfinite (object->distance))
      g_snprintf (label, sizeof (label), "#%u %.2fm", object->id,
          object->distance);
    else
      g_snprintf (label, sizeof (label), "#%u %.1fpx", object->id,
          object->disparity);
    reldisp_canvas_label (canvas, x_offset + (gint) MAX (0.0, b->x0),
        (gint) MAX ((gdouble) line_height + 4, b->y0 - line_height), label,
        scale, COLOUR_TEXT, colour);
  }

  if (o && o->valid) {
    if (has_distance && isfinite (o->distance))
      g_snprintf (label, sizeof (label), "%s #%u d=%.2fpx Z=%.2fm", name,
          o->id, o->disparity, o->distance);
    else
      g_snprintf (label, sizeof (label), "%s #%u d=%.2fpx rel=%.2f", name,
          o->id, o->disparity, o->relative_distance);
  } else if (result->state == RELDISP_FRAME_STALE) {
    g_snprintf (label, sizeof (label), "%s waiting for both cameras", name);
  } else if (result->state != RELDISP_FRAME_ANALYSED) {
    g_snprintf (label, sizeof (label), "%s starting", name);
  } else if (m->brightness_change) {
    g_snprintf (label, sizeof (label), "%s brightness changed", name);
  } else if (!m->motion) {
    g_snprintf (label, sizeof (label), "%s no motion", name);
  } else {
    g_snprintf (label, sizeof (label), "%s not valid", name);
  }
  reldisp_canvas_label (canvas, x_offset + 4, 4, label, scale, COLOUR_TEXT,
      COLOUR_BACKING);

  /* How the cameras are mounted, once known: what to straighten.  Toe-in
   * is certain (and at least this much) only when even the farthest movers
   * show a negative disparity. */
  if (camera == RELDISP_CAMERA_LEFT) {
    gboolean toed_in = alignment->far_known && alignment->far_disparity < 0.0;
    gchar vertical[48] = "", toe_in[48] = "";

    if (alignment->vertical_offset_known)
      /* No "-0.0" for straight cameras. */
      g_snprintf (vertical, sizeof (vertical), "vertical offset %.1fpx ",
          fabs (alignment->vertical_offset) < 0.05 ? 0.0 :
          alignment->vertical_offset);
    if (toed_in)
      g_snprintf (toe_in, sizeof (toe_in), "toe-in >= %.1fpx",
          -alignment->far_disparity);
    if (vertical[0] || toe_in[0]) {
      g_snprintf (label, sizeof (label), "%s%s", vertical, toe_in);
      reldisp_canvas_label (canvas, x_offset + 4, height - line_height - 4,
          label, scale, COLOUR_TEXT, COLOUR_BACKING);
    }
  }
}

static void
params_of_settings (const GstRelDispSettings * s, ReldispParams * p)
{
  reldisp_params_init_defaults (p);
  p->threshold = s->threshold;
  p->blur_sigma = s->blur_sigma;
  p->min_pixels = s->min_pixels;
  p->border_margin = s->border_margin;
  p->vertical_tolerance = s->vertical_tolerance;
  p->noise_factor = s->noise_factor;
  p->baseline = s->baseline;
  p->hfov = s->hfov;
  p->disparity_offset = s->disparity_offset;
  p->separate_objects = s->separate_objects;
  p->max_objects = s->max_objects;
  p->min_area = s->min_area;
  p->merge_distance = s->merge_distance;
  p->min_disparity = s->min_disparity;
  p->max_disparity = s->max_disparity;
  p->vertical_offset = s->vertical_offset;
  p->distance_scale = s->distance_scale;
  p->smoothing = s->smoothing;
  p->smoothing_beta = s->smoothing_beta;
}

static GstFlowReturn
gst_reldisp_aggregate_frames (GstVideoAggregator * vagg, GstBuffer * outbuf)
{
  GstRelDisp *self = GST_RELDISP (vagg);
  GstAggregator *agg = GST_AGGREGATOR (vagg);
  GstRelDispState *state = &self->state;
  GstRelDispSettings settings;
  ReldispParams params;
  GstVideoFrame inputs[2], out_frame;
  gboolean mapped[2] = { FALSE, FALSE };
  ReldispPlane planes[2];
  const ReldispPlane *fresh[2] = { NULL, NULL };
  GstVideoFrame *views[2] = { NULL, NULL };
  GstBuffer *buffers[2];
  ReldispResult result;
  ReldispStatus status;
  ReldispCanvas canvas;
  FrameTimes times;
  GstSegment *segment;
  GstStructure *structure = NULL;
  GstStructure *message = NULL;
  gint offsets[2];
  gint widths[2], heights[2];
  gint width = 0, height = 0, c;
  gboolean has_distance;
  gboolean sizes_in_transition = FALSE;
  gint negotiated_widths[2] = { 0, 0 }, negotiated_heights[2] = { 0, 0 };
  GstFlowReturn ret = GST_FLOW_OK;

  GST_OBJECT_LOCK (self);
  settings = self->settings;
  GST_OBJECT_UNLOCK (self);
  params_of_settings (&settings, &params);
  /* The core's rule for when a metric distance is known. */
  has_distance = reldisp_distance_from_disparity (&params, 1, 1.0, NULL, NULL);

  g_mutex_lock (&self->analyzer_lock);
  if (!state->analyzer) {
    g_mutex_unlock (&self->analyzer_lock);
    return GST_FLOW_NOT_NEGOTIATED;
  }
  status = reldisp_analyzer_set_params (state->analyzer, &params);
  if (status != RELDISP_OK) {
    gchar *why = g_strdup (reldisp_analyzer_last_error (state->analyzer));

    g_mutex_unlock (&self->analyzer_lock);
    /* The property ranges keep most of this from happening; the rest
     * (min-disparity above max-disparity) is named here. */
    GST_ELEMENT_ERROR (self, LIBRARY, SETTINGS,
        ("Invalid reldisp settings: %s", why),
        ("reldisp_analyzer_set_params() returned %s",
            reldisp_status_to_string (status)));
    g_free (why);
    return GST_FLOW_ERROR;
  }
  g_mutex_unlock (&self->analyzer_lock);

  if (get_input_sizes (self, widths, heights) &&
      (widths[0] != widths[1] || heights[0] != heights[1])) {
    if (get_negotiated_sizes (self, negotiated_widths, negotiated_heights) &&
        (negotiated_widths[0] != negotiated_widths[1] ||
            negotiated_heights[0] != negotiated_heights[1])) {
      post_size_mismatch (self, "aggregate_frames", negotiated_widths,
          negotiated_heights);
      return GST_FLOW_NOT_NEGOTIATED;
    }
    /* Both changed size; one camera's frame at the new size is not here
     * yet.  Nothing is compared across sizes: this frame is stale. */
    sizes_in_transition = TRUE;
  }

  segment = &GST_AGGREGATOR_PAD (agg->srcpad)->segment;
  times.timestamp = GST_BUFFER_PTS (outbuf);
  times.duration = GST_BUFFER_DURATION (outbuf);
  times.running_time = gst_segment_to_running_time (segment, GST_FORMAT_TIME,
      times.timestamp);
  times.stream_time = gst_segment_to_stream_time (segment, GST_FORMAT_TIME,
      times.timestamp);

  for (c = 0; c < 2; c++) {
    GstVideoAggregatorPad *pad = self->pads[c];
    GstBuffer *buffer = gst_video_aggregator_pad_get_current_buffer (pad);
    GstVideoFrame *prepared = gst_video_aggregator_pad_get_prepared_frame (pad);

    buffers[c] = buffer;
    if (prepared && prepared->buffer)
      views[c] = prepared;
    if (!buffer || gst_buffer_get_size (buffer) == 0)
      continue;
    if (sizes_in_transition) {
      /* The camera still at the old size is shown as missing. */
      if (widths[c] != negotiated_widths[c] ||
          heights[c] != negotiated_heights[c])
        views[c] = NULL;
      continue;
    }
    /* A repeat of the buffer analysed last time is not new. */
    if (buffer == state->last_buffer[c] &&
        GST_BUFFER_PTS (buffer) == state->last_pts[c])
      continue;
    if (!gst_video_frame_map (&inputs[c], &pad->info, buffer, GST_MAP_READ)) {
      GST_ELEMENT_ERROR (self, STREAM, FAILED,
          ("Could not read the %s camera's frame",
              c == 0 ? "left" : "right"),
          ("gst_video_frame_map() failed on %s for the buffer at %"
              GST_TIME_FORMAT, GST_PAD_NAME (pad),
              GST_TIME_ARGS (GST_BUFFER_PTS (buffer))));
      ret = GST_FLOW_ERROR;
      goto done;
    }
    mapped[c] = TRUE;
    if (!luma_of_frame (state, c, &inputs[c], &planes[c])) {
      GST_ELEMENT_ERROR (self, RESOURCE, NO_SPACE_LEFT,
          ("Out of memory reading the %s camera's frame",
              c == 0 ? "left" : "right"),
          ("g_try_malloc() of %dx%d bytes failed",
              GST_VIDEO_FRAME_WIDTH (&inputs[c]),
              GST_VIDEO_FRAME_HEIGHT (&inputs[c])));
      ret = GST_FLOW_ERROR;
      goto done;
    }
    fresh[c] = &planes[c];
    width = planes[c].width;
    height = planes[c].height;
  }
  if (sizes_in_transition) {
    width = negotiated_widths[0];
    height = negotiated_heights[0];
  } else if (width == 0) {
    width = widths[0] > 0 ? widths[0] : widths[1];
    height = heights[0] > 0 ? heights[0] : heights[1];
  }

  if (settings.output == GST_RELDISP_OUTPUT_MOTION && width > 0) {
    for (c = 0; c < 2; c++) {
      if (!ensure_scratch (&state->mask[c], &state->mask_size[c],
              (gsize) width * height)) {
        GST_ELEMENT_ERROR (self, RESOURCE, NO_SPACE_LEFT,
            ("Out of memory for the motion masks"),
            ("g_try_malloc() of %dx%d bytes failed", width, height));
        ret = GST_FLOW_ERROR;
        goto done;
      }
    }
  }

  g_mutex_lock (&self->analyzer_lock);
  if (!state->analyzer) {
    g_mutex_unlock (&self->analyzer_lock);
    ret = GST_FLOW_FLUSHING;
    goto done;
  }
  status = reldisp_analyzer_process_with_masks (state->analyzer, fresh[0],
      fresh[1], GST_CLOCK_TIME_IS_VALID (times.running_time) ?
      (gint64) times.running_time : -1,
      settings.output == GST_RELDISP_OUTPUT_MOTION ? state->mask[0] : NULL,
      width, settings.output == GST_RELDISP_OUTPUT_MOTION ?
      state->mask[1] : NULL, width, &result);
  /* Whatever the outcome, the core may now read what it was given. */
  for (c = 0; c < 2; c++) {
    if (fresh[c]) {
      keep_frame (state, c, &inputs[c]);
      mapped[c] = FALSE;
    }
  }
  if (status != RELDISP_OK) {
    gchar *why = g_strdup (reldisp_analyzer_last_error (state->analyzer));

    g_mutex_unlock (&self->analyzer_lock);
    GST_ELEMENT_ERROR (self, STREAM, FAILED,
        ("Could not analyse the stereo frame: %s", why),
        ("reldisp_analyzer_process_with_masks() returned %s",
            reldisp_status_to_string (status)));
    g_free (why);
    ret = GST_FLOW_ERROR;
    goto done;
  }
  g_mutex_unlock (&self->analyzer_lock);
  GST_LOG_OBJECT (self, "output %" GST_TIME_FORMAT ": left %s, right %s, "
      "%s, %s; motion %d/%d, boxes %.2f-%.2f x %.2f-%.2f / %.2f-%.2f x "
      "%.2f-%.2f", GST_TIME_ARGS (times.timestamp),
      fresh[0] ? "new" : "repeat", fresh[1] ? "new" : "repeat",
      reldisp_frame_state_to_string (result.state),
      result.n_objects && result.objects[0].valid ? "valid" : "not valid",
      result.cameras[0].motion, result.cameras[1].motion,
      result.cameras[0].x0, result.cameras[0].x1, result.cameras[0].y0,
      result.cameras[0].y1, result.cameras[1].x0, result.cameras[1].x1,
      result.cameras[1].y0, result.cameras[1].y1);
  /* Frames the core took are the reference now; a stale stereo frame takes
   * neither. */
  if (result.state != RELDISP_FRAME_STALE) {
    for (c = 0; c < 2; c++) {
      state->last_buffer[c] = buffers[c];
      state->last_pts[c] = buffers[c] ? GST_BUFFER_PTS (buffers[c]) :
          GST_CLOCK_TIME_NONE;
    }
  }
  if (result.width != width || result.height != height) {
    /* Neither camera had a frame: the core kept its own idea of the size. */
    result.width = width;
    result.height = height;
  }
  if (settings.output == GST_RELDISP_OUTPUT_MOTION && !fresh[0] && !fresh[1]
      && width > 0) {
    memset (state->mask[0], 0, (gsize) width * height);
    memset (state->mask[1], 0, (gsize) width * height);
  }

  /* Compose the picture. */
  if (!gst_video_frame_map (&out_frame, &vagg->info, outbuf, GST_MAP_WRITE)) {
    GST_ELEMENT_ERROR (self, STREAM, FAILED,
        ("Could not write the output frame"),
        ("gst_video_frame_map() failed on the output buffer at %"
            GST_TIME_FORMAT, GST_TIME_ARGS (GST_BUFFER_PTS (outbuf))));
    ret = GST_FLOW_ERROR;
    goto done;
  }
  canvas_of_frame (&out_frame, &canvas);
  view_offsets (settings.output, width, offsets);
  for (c = 0; c < 2; c++) {
    if (offsets[c] < 0)
      continue;
    if (settings.output == GST_RELDISP_OUTPUT_MOTION) {
      if (state->mask[c] && width > 0)
        reldisp_canvas_put_grey (&canvas, offsets[c], 0, state->mask[c],
            width, width, height);
    } else if (views[c]) {
      copy_view (&out_frame, views[c], offsets[c]);
    } else {
      /* No frame from this camera (not started, or at EOS): black. */
      reldisp_canvas_fill (&canvas, offsets[c], 0, width, height, 0x000000);
    }
  }
  if (settings.annotate) {
    for (c = 0; c < 2; c++) {
      if (offsets[c] >= 0)
        annotate_view (&canvas, &result, c, offsets[c], has_distance);
    }
  }
  gst_video_frame_unmap (&out_frame);

  structure = structure_of_result (&result, &times, has_distance);
  attach_metas (outbuf, &result, offsets, has_distance, structure);

  if (settings.message_interval == 0) {
    if (settings.post_messages)
      message = gst_structure_copy (structure);
  } else {
    GstRelDispSummary *sum = &state->summary;

    accumulate_summary (sum, &result, &times);
    if (GST_CLOCK_TIME_IS_VALID (times.running_time) &&
        GST_CLOCK_TIME_IS_VALID (sum->first_running_time) &&
        times.running_time + (GST_CLOCK_TIME_IS_VALID (times.duration) ?
            times.duration : 0) - sum->first_running_time >=
        settings.message_interval) {
      if (settings.post_messages)
        message = structure_of_summary (sum, &params,
            gst_segment_to_stream_time (segment, GST_FORMAT_TIME,
                sum->first_pts));
      reset_summary (sum);
    }
  }

done:
  for (c = 0; c < 2; c++) {
    if (mapped[c])
      gst_video_frame_unmap (&inputs[c]);
  }
  if (structure)
    gst_structure_free (structure);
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
  self->settings.distance_scale = calibration.distance_scale;
  self->settings.disparity_offset = calibration.disparity_offset;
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
