/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * reldisptestsrc: one view of a synthetic stereo camera with ground truth.
 */

/**
 * SECTION:element-reldisptestsrc
 * @title: reldisptestsrc
 *
 * Renders one view (#GstRelDispTestSrc:view) of a deterministic 3D scene
 * through a pinhole camera: a static textured wall 6 m away and a textured
 * human figure in front, moving as #GstRelDispTestSrc:scenario says.  Two
 * instances, `view=left` and `view=right`, are two cameras
 * #GstRelDispTestSrc:baseline metres apart, parallel unless
 * #GstRelDispTestSrc:convergence toes them in.  A frame depends only on its
 * time, so the two views stay in sync in any pipeline.
 *
 * Every buffer carries a #GstCustomMeta named "GstRelDispTruthMeta" whose
 * structure "reldisp-truth" holds the ground truth; with
 * #GstRelDispTestSrc:post-messages the same structure is posted as an
 * element message named "reldisptestsrc".  Fields: `timestamp` (guint64),
 * `brightness` (gdouble, the global gain of the frame), `n-figures` (gint),
 * for the first figure `depth`, `leftmost-depth`, `rightmost-depth` (metres)
 * and `disparity`, `leftmost-disparity`, `rightmost-disparity` (px, left
 * view x minus right view x of the figure's centre and of its left-most and
 * right-most points), `band-disparity` (px, of the crowd's tape; 0
 * without one), and `figures`, a list of structures "figure" with the same
 * fields for every figure plus `id` (gint, the figure's own number, 1 up),
 * `within-both-views` (gboolean: left to right, it lies wholly in both
 * views) and `occluded` (gboolean: a nearer figure overlaps it in a view).
 *
 * ## Example launch lines
 * |[
 * gst-launch-1.0 reldisptestsrc view=left ! r.sink_left \
 *   reldisptestsrc view=right ! r.sink_right \
 *   reldisp name=r baseline=0.08 hfov=60 ! videoconvert ! autovideosink
 * ]| A person walking between 0.7 m and 1.7 m, measured by reldisp.
 * |[
 * gst-launch-1.0 -m reldisptestsrc view=left scenario=stand distance=2.4 \
 *   post-messages=true num-buffers=30 ! fakesink
 * ]| The ground truth of the stand scenario at 2.4 m, printed.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <string.h>

#include <gst/video/video.h>

#include "gstreldisptestsrc.h"
#include "reldisp-scene.h"

GST_DEBUG_CATEGORY_STATIC (gst_reldisp_test_src_debug);
#define GST_CAT_DEFAULT gst_reldisp_test_src_debug

/* The scene's parameters take the scene's defaults
 * (reldisp_scene_params_init_defaults); these are the element's own. */
#define DEFAULT_VIEW RELDISP_CAMERA_LEFT
#define DEFAULT_IS_LIVE FALSE
#define DEFAULT_POST_MESSAGES FALSE
#define DEFAULT_TIME_OFFSET 0
#define DEFAULT_STAMP_EXPOSURE TRUE

enum
{
  PROP_0,
  PROP_VIEW,
  PROP_SCENARIO,
  PROP_BASELINE,
  PROP_HFOV,
  PROP_CONVERGENCE,
  PROP_VERTICAL_SHIFT,
  PROP_DISTANCE,
  PROP_NOISE,
  PROP_FLICKER,
  PROP_GAIN,
  PROP_BLUR,
  PROP_DISTORTION,
  PROP_IS_LIVE,
  PROP_POST_MESSAGES,
  PROP_TIME_OFFSET,
  PROP_STAMP_EXPOSURE,
};

#define SRC_FORMATS "{ I420, YV12, NV12, NV21, GRAY8, YUY2, UYVY, RGBx, " \
  "BGRx, xRGB, xBGR, RGBA, BGRA, ARGB, ABGR, RGB, BGR }"

static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE ("src",
    GST_PAD_SRC, GST_PAD_ALWAYS,
    GST_STATIC_CAPS (GST_VIDEO_CAPS_MAKE (SRC_FORMATS)));

/* Property values, under the object lock. */
typedef struct
{
  ReldispCamera view;
  ReldispSceneParams scene;
  gboolean post_messages;
  gint64 time_offset;
  gboolean stamp_exposure;
} GstRelDispTestSrcSettings;

struct _GstRelDispTestSrc
{
  GstPushSrc parent;

  GstRelDispTestSrcSettings settings;

  /* Streaming state: built in start/set_caps, freed in stop; used from the
   * streaming thread. */
  ReldispScene *scene;
  GstVideoInfo info;
  gboolean have_info;
  guint64 n_frames;
  guint8 *luma;
  guint8 *surface;
  gsize plane_size;
  /* One frame period once caps are set, else GST_CLOCK_TIME_NONE; under
   * the object lock (latency queries come from any thread). */
  GstClockTime frame_period;
};

#define gst_reldisp_test_src_parent_class parent_class
G_DEFINE_TYPE_WITH_CODE (GstRelDispTestSrc, gst_reldisp_test_src,
    GST_TYPE_PUSH_SRC,
    GST_DEBUG_CATEGORY_INIT (gst_reldisp_test_src_debug, "reldisptestsrc", 0,
        "synthetic stereo camera"))
GST_ELEMENT_REGISTER_DEFINE (reldisptestsrc, "reldisptestsrc", GST_RANK_NONE,
    GST_TYPE_RELDISP_TEST_SRC)

GType
gst_reldisp_test_src_view_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {RELDISP_CAMERA_LEFT, "The left camera", "left"},
    {RELDISP_CAMERA_RIGHT, "The right camera", "right"},
    {0, NULL, NULL}
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstRelDispTestSrcView", values);
    g_once_init_leave (&type, t);
  }
  return type;
}

GType
gst_reldisp_test_src_scenario_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {RELDISP_SCENARIO_WALK, "Walks back and forth between 0.7 m and 1.7 m, "
          "arms swinging", "walk"},
    {RELDISP_SCENARIO_ROTATE, "Stands at 1 m turning the shoulders about "
          "+-50 degrees", "rotate"},
    {RELDISP_SCENARIO_STAND, "Stands at the distance property waving one arm",
        "stand"},
    {RELDISP_SCENARIO_TWO, "Two figures at different depths", "two"},
    {RELDISP_SCENARIO_CROSS,
        "Two figures walking sideways, the far one passing behind", "cross"},
    {RELDISP_SCENARIO_SIDEWAYS,
          "One figure walking sideways across the view at 2 m, 0.8 m/s",
        "sideways"},
    {RELDISP_SCENARIO_STILL,
          "One figure standing still at the stand distance (nothing moves)",
        "still"},
    {RELDISP_SCENARIO_CROWD,
          "Six figures at 1.5 to 7 m walking in different directions and "
          "one at 8 m waving, with shadows and a fluttering tape", "crowd"},
    {0, NULL, NULL}
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstRelDispTestSrcScenario", values);
    g_once_init_leave (&type, t);
  }
  return type;
}

static void gst_reldisp_test_src_finalize (GObject * object);
static void gst_reldisp_test_src_set_property (GObject * object,
    guint prop_id, const GValue * value, GParamSpec * pspec);
static void gst_reldisp_test_src_get_property (GObject * object,
    guint prop_id, GValue * value, GParamSpec * pspec);
static gboolean gst_reldisp_test_src_start (GstBaseSrc * src);
static gboolean gst_reldisp_test_src_stop (GstBaseSrc * src);
static GstCaps *gst_reldisp_test_src_fixate (GstBaseSrc * src, GstCaps * caps);
static gboolean gst_reldisp_test_src_set_caps (GstBaseSrc * src,
    GstCaps * caps);
static gboolean gst_reldisp_test_src_query (GstBaseSrc * src, GstQuery * query);
static gboolean gst_reldisp_test_src_is_seekable (GstBaseSrc * src);
static gboolean gst_reldisp_test_src_do_seek (GstBaseSrc * src,
    GstSegment * segment);
static void gst_reldisp_test_src_get_times (GstBaseSrc * src,
    GstBuffer * buffer, GstClockTime * start, GstClockTime * end);
static GstFlowReturn gst_reldisp_test_src_fill (GstPushSrc * src,
    GstBuffer * buffer);

#define READY_PARAM_FLAGS (G_PARAM_READWRITE | GST_PARAM_MUTABLE_READY | \
    G_PARAM_STATIC_STRINGS)

static void
gst_reldisp_test_src_class_init (GstRelDispTestSrcClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseSrcClass *base_class = GST_BASE_SRC_CLASS (klass);
  GstPushSrcClass *push_class = GST_PUSH_SRC_CLASS (klass);
  static const gchar *no_tags[] = { NULL };
  ReldispSceneParams scene_defaults;

  reldisp_scene_params_init_defaults (&scene_defaults);
  gobject_class->finalize = gst_reldisp_test_src_finalize;
  gobject_class->set_property = gst_reldisp_test_src_set_property;
  gobject_class->get_property = gst_reldisp_test_src_get_property;

  /**
   * GstRelDispTestSrc:view:
   *
   * Which of the two cameras this source is.
   */
  g_object_class_install_property (gobject_class, PROP_VIEW,
      g_param_spec_enum ("view", "View",
          "Which of the two cameras this source is (left or right)",
          GST_TYPE_RELDISP_TEST_SRC_VIEW, DEFAULT_VIEW, READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:scenario:
   *
   * What the figure does.
   */
  g_object_class_install_property (gobject_class, PROP_SCENARIO,
      g_param_spec_enum ("scenario", "Scenario",
          "What the figures in the scene do (walk toward and away, rotate, "
          "stand, two at once, cross)", GST_TYPE_RELDISP_TEST_SRC_SCENARIO,
          scene_defaults.scenario, READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:baseline:
   *
   * Distance between the two cameras in metres.
   */
  g_object_class_install_property (gobject_class, PROP_BASELINE,
      g_param_spec_double ("baseline", "Baseline",
          "Distance between the two cameras in metres", 0.001, 10.0,
          scene_defaults.baseline, READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:hfov:
   *
   * Horizontal field of view in degrees.
   */
  g_object_class_install_property (gobject_class, PROP_HFOV,
      g_param_spec_double ("hfov", "Horizontal field of view",
          "Horizontal field of view in degrees", 1.0, 170.0,
          scene_defaults.hfov, READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:convergence:
   *
   * Toe-in between the two optical axes in degrees (each camera turns half
   * of it toward the other); 0 = parallel.
   */
  g_object_class_install_property (gobject_class, PROP_CONVERGENCE,
      g_param_spec_double ("convergence", "Convergence",
          "Toe-in between the optical axes in degrees (0 = parallel)", -30.0,
          30.0, scene_defaults.convergence, READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:vertical-shift:
   *
   * The right view is moved down by this many pixels (vertically misaligned
   * cameras).
   */
  g_object_class_install_property (gobject_class, PROP_VERTICAL_SHIFT,
      g_param_spec_double ("vertical-shift", "Vertical shift",
          "Pixels the right view is moved down (misaligned cameras)", -1000.0,
          1000.0, scene_defaults.vertical_shift, READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:distance:
   *
   * Distance of the figure in the stand scenario, metres.
   */
  g_object_class_install_property (gobject_class, PROP_DISTANCE,
      g_param_spec_double ("distance", "Distance",
          "Distance of the figure in the stand scenario in metres", 0.3, 5.5,
          scene_defaults.distance, READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:noise:
   *
   * Sensor noise: sigma of Gaussian noise in grey levels.
   */
  g_object_class_install_property (gobject_class, PROP_NOISE,
      g_param_spec_double ("noise", "Noise",
          "Sensor noise sigma in grey levels", 0.0, 100.0, scene_defaults.noise,
          READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:flicker:
   *
   * Global brightness changes (auto-exposure steps and mains flicker), as a
   * fraction of the brightness.
   */
  g_object_class_install_property (gobject_class, PROP_FLICKER,
      g_param_spec_double ("flicker", "Flicker",
          "Global brightness changes as a fraction of the brightness", 0.0,
          1.0, scene_defaults.flicker, READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:gain:
   *
   * This camera's brightness as a multiple of the scene's: two webcams
   * seldom agree on exposure and gain.
   */
  g_object_class_install_property (gobject_class, PROP_GAIN,
      g_param_spec_double ("gain", "Gain",
          "Brightness of this view in times the scene's (exposure and gain)",
          0.1, 4.0, scene_defaults.gain, READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:blur:
   *
   * A softer lens (or one out of focus): sigma of a Gaussian blur of this
   * view, pixels.
   */
  g_object_class_install_property (gobject_class, PROP_BLUR,
      g_param_spec_double ("blur", "Blur",
          "Softness of this view's lens, Gaussian sigma in pixels", 0.0, 10.0,
          scene_defaults.blur, READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:distortion:
   *
   * Radial lens distortion k1 (Brown-Conrady, normalised image
   * coordinates; negative is barrel, as in most webcams).  The truth stays
   * that of the ideal camera, so that reldisp's #GstRelDisp:k1 can be
   * checked against it.
   */
  g_object_class_install_property (gobject_class, PROP_DISTORTION,
      g_param_spec_double ("distortion", "Distortion",
          "Radial lens distortion k1 in normalised image coordinates "
          "(negative: barrel)", -0.5, 0.5, scene_defaults.distortion,
          READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:is-live:
   *
   * Act as a live source (frames on the clock, like a camera).  The
   * latency, a frame period, is known once the caps are set; a latency
   * message says when.
   */
  g_object_class_install_property (gobject_class, PROP_IS_LIVE,
      g_param_spec_boolean ("is-live", "Is live", "Act as a live source",
          DEFAULT_IS_LIVE, READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:post-messages:
   *
   * Post the ground truth of each frame as an element message.
   */
  /**
   * GstRelDispTestSrc:time-offset:
   *
   * This camera exposes so many nanoseconds after the frame's slot
   * (free-running cameras): the scene is rendered then.
   */
  g_object_class_install_property (gobject_class, PROP_TIME_OFFSET,
      g_param_spec_int64 ("time-offset", "Time offset",
          "Nanoseconds this camera exposes after the frame's slot "
          "(free-running cameras)", 0, GST_SECOND, DEFAULT_TIME_OFFSET,
          READY_PARAM_FLAGS));

  /**
   * GstRelDispTestSrc:stamp-exposure:
   *
   * Stamp each buffer with its exposure time (as v4l2src does with the
   * driver's capture time); off, with the frame's slot, so that the
   * timestamps carry no #GstRelDispTestSrc:time-offset (cameras stamped on
   * arrival).
   */
  g_object_class_install_property (gobject_class, PROP_STAMP_EXPOSURE,
      g_param_spec_boolean ("stamp-exposure", "Stamp exposure",
          "Stamp buffers with their exposure time (off: with the frame slot, "
          "without the time offset)", DEFAULT_STAMP_EXPOSURE,
          READY_PARAM_FLAGS));

  g_object_class_install_property (gobject_class, PROP_POST_MESSAGES,
      g_param_spec_boolean ("post-messages", "Post messages",
          "Post the ground truth of each frame as a \"reldisptestsrc\" "
          "element message", DEFAULT_POST_MESSAGES,
          G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING |
          G_PARAM_STATIC_STRINGS));

  gst_element_class_add_static_pad_template (element_class, &src_template);
  gst_element_class_set_static_metadata (element_class,
      "Synthetic stereo camera", "Source/Video",
      "One view of a synthetic stereo scene with ground truth",
      "gst-reldisp developers");

  base_class->start = GST_DEBUG_FUNCPTR (gst_reldisp_test_src_start);
  base_class->stop = GST_DEBUG_FUNCPTR (gst_reldisp_test_src_stop);
  base_class->fixate = GST_DEBUG_FUNCPTR (gst_reldisp_test_src_fixate);
  base_class->set_caps = GST_DEBUG_FUNCPTR (gst_reldisp_test_src_set_caps);
  base_class->is_seekable =
      GST_DEBUG_FUNCPTR (gst_reldisp_test_src_is_seekable);
  base_class->do_seek = GST_DEBUG_FUNCPTR (gst_reldisp_test_src_do_seek);
  base_class->get_times = GST_DEBUG_FUNCPTR (gst_reldisp_test_src_get_times);
  base_class->query = GST_DEBUG_FUNCPTR (gst_reldisp_test_src_query);
  push_class->fill = GST_DEBUG_FUNCPTR (gst_reldisp_test_src_fill);

  gst_type_mark_as_plugin_api (GST_TYPE_RELDISP_TEST_SRC_VIEW, 0);
  gst_type_mark_as_plugin_api (GST_TYPE_RELDISP_TEST_SRC_SCENARIO, 0);

  gst_meta_register_custom (GST_RELDISP_TRUTH_META_NAME, no_tags, NULL, NULL,
      NULL);
}

static void
gst_reldisp_test_src_init (GstRelDispTestSrc * self)
{
  self->settings.view = DEFAULT_VIEW;
  reldisp_scene_params_init_defaults (&self->settings.scene);
  self->settings.post_messages = DEFAULT_POST_MESSAGES;
  self->settings.time_offset = DEFAULT_TIME_OFFSET;
  self->settings.stamp_exposure = DEFAULT_STAMP_EXPOSURE;
  gst_base_src_set_format (GST_BASE_SRC (self), GST_FORMAT_TIME);
  gst_base_src_set_live (GST_BASE_SRC (self), DEFAULT_IS_LIVE);
  self->frame_period = GST_CLOCK_TIME_NONE;
}

static void
free_state (GstRelDispTestSrc * self)
{
  g_clear_pointer (&self->scene, reldisp_scene_free);
  g_clear_pointer (&self->luma, g_free);
  g_clear_pointer (&self->surface, g_free);
  self->plane_size = 0;
}

static void
gst_reldisp_test_src_finalize (GObject * object)
{
  free_state (GST_RELDISP_TEST_SRC (object));
  G_OBJECT_CLASS (parent_class)->finalize (object);
}

static void
gst_reldisp_test_src_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  GstRelDispTestSrc *self = GST_RELDISP_TEST_SRC (object);
  ReldispSceneParams *scene = &self->settings.scene;

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_VIEW:
      self->settings.view = g_value_get_enum (value);
      break;
    case PROP_SCENARIO:
      scene->scenario = g_value_get_enum (value);
      break;
    case PROP_BASELINE:
      scene->baseline = g_value_get_double (value);
      break;
    case PROP_HFOV:
      scene->hfov = g_value_get_double (value);
      break;
    case PROP_CONVERGENCE:
      scene->convergence = g_value_get_double (value);
      break;
    case PROP_VERTICAL_SHIFT:
      scene->vertical_shift = g_value_get_double (value);
      break;
    case PROP_DISTANCE:
      scene->distance = g_value_get_double (value);
      break;
    case PROP_NOISE:
      scene->noise = g_value_get_double (value);
      break;
    case PROP_FLICKER:
      scene->flicker = g_value_get_double (value);
      break;
    case PROP_GAIN:
      scene->gain = g_value_get_double (value);
      break;
    case PROP_BLUR:
      scene->blur = g_value_get_double (value);
      break;
    case PROP_DISTORTION:
      scene->distortion = g_value_get_double (value);
      break;
    case PROP_IS_LIVE:
      GST_OBJECT_UNLOCK (self);
      gst_base_src_set_live (GST_BASE_SRC (self), g_value_get_boolean (value));
      return;
    case PROP_POST_MESSAGES:
      self->settings.post_messages = g_value_get_boolean (value);
      break;
    case PROP_TIME_OFFSET:
      self->settings.time_offset = g_value_get_int64 (value);
      break;
    case PROP_STAMP_EXPOSURE:
      self->settings.stamp_exposure = g_value_get_boolean (value);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
gst_reldisp_test_src_get_property (GObject * object, guint prop_id,
    GValue * value, GParamSpec * pspec)
{
  GstRelDispTestSrc *self = GST_RELDISP_TEST_SRC (object);
  ReldispSceneParams *scene = &self->settings.scene;

  if (prop_id == PROP_IS_LIVE) {
    g_value_set_boolean (value, gst_base_src_is_live (GST_BASE_SRC (self)));
    return;
  }
  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_VIEW:
      g_value_set_enum (value, self->settings.view);
      break;
    case PROP_SCENARIO:
      g_value_set_enum (value, scene->scenario);
      break;
    case PROP_BASELINE:
      g_value_set_double (value, scene->baseline);
      break;
    case PROP_HFOV:
      g_value_set_double (value, scene->hfov);
      break;
    case PROP_CONVERGENCE:
      g_value_set_double (value, scene->convergence);
      break;
    case PROP_VERTICAL_SHIFT:
      g_value_set_double (value, scene->vertical_shift);
      break;
    case PROP_DISTANCE:
      g_value_set_double (value, scene->distance);
      break;
    case PROP_NOISE:
      g_value_set_double (value, scene->noise);
      break;
    case PROP_FLICKER:
      g_value_set_double (value, scene->flicker);
      break;
    case PROP_GAIN:
      g_value_set_double (value, scene->gain);
      break;
    case PROP_BLUR:
      g_value_set_double (value, scene->blur);
      break;
    case PROP_DISTORTION:
      g_value_set_double (value, scene->distortion);
      break;
    case PROP_POST_MESSAGES:
      g_value_set_boolean (value, self->settings.post_messages);
      break;
    case PROP_TIME_OFFSET:
      g_value_set_int64 (value, self->settings.time_offset);
      break;
    case PROP_STAMP_EXPOSURE:
      g_value_set_boolean (value, self->settings.stamp_exposure);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static gboolean
gst_reldisp_test_src_start (GstBaseSrc * src)
{
  GstRelDispTestSrc *self = GST_RELDISP_TEST_SRC (src);
  ReldispSceneParams params;
  const gchar *why = NULL;

  GST_OBJECT_LOCK (self);
  params = self->settings.scene;
  GST_OBJECT_UNLOCK (self);

  free_state (self);
  self->scene = reldisp_scene_new (&params, &why);
  if (!self->scene) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("Invalid synthetic scene settings: %s", why),
        ("reldisp_scene_new() failed: %s", why));
    return FALSE;
  }
  self->n_frames = 0;
  self->have_info = FALSE;
  return TRUE;
}

static gboolean
gst_reldisp_test_src_stop (GstBaseSrc * src)
{
  free_state (GST_RELDISP_TEST_SRC (src));
  return TRUE;
}

static GstCaps *
gst_reldisp_test_src_fixate (GstBaseSrc * src, GstCaps * caps)
{
  GstStructure *s;

  caps = gst_caps_make_writable (caps);
  s = gst_caps_get_structure (caps, 0);
  gst_structure_fixate_field_nearest_int (s, "width", 640);
  gst_structure_fixate_field_nearest_int (s, "height", 480);
  gst_structure_fixate_field_nearest_fraction (s, "framerate", 30, 1);
  if (gst_structure_has_field (s, "pixel-aspect-ratio"))
    gst_structure_fixate_field_nearest_fraction (s, "pixel-aspect-ratio", 1, 1);
  return GST_BASE_SRC_CLASS (parent_class)->fixate (src, caps);
}

static gboolean
gst_reldisp_test_src_set_caps (GstBaseSrc * src, GstCaps * caps)
{
  GstRelDispTestSrc *self = GST_RELDISP_TEST_SRC (src);
  GstVideoInfo info;
  GstClockTime period;
  gboolean period_changed;
  gsize size;

  if (!gst_video_info_from_caps (&info, caps) ||
      GST_VIDEO_INFO_FPS_N (&info) <= 0 || GST_VIDEO_INFO_FPS_D (&info) <= 0) {
    gchar *str = gst_caps_to_string (caps);

    GST_ELEMENT_ERROR (self, CORE, NEGOTIATION,
        ("reldisptestsrc needs a fixed size and a framerate above 0"),
        ("set_caps: cannot use %s", str));
    g_free (str);
    return FALSE;
  }
  size = (gsize) GST_VIDEO_INFO_WIDTH (&info) * GST_VIDEO_INFO_HEIGHT (&info);
  if (size != self->plane_size) {
    g_free (self->luma);
    g_free (self->surface);
    self->luma = g_try_malloc (size);
    self->surface = g_try_malloc (size);
    if (!self->luma || !self->surface) {
      g_clear_pointer (&self->luma, g_free);
      g_clear_pointer (&self->surface, g_free);
      self->plane_size = 0;
      GST_ELEMENT_ERROR (self, RESOURCE, NO_SPACE_LEFT,
          ("Out of memory for %dx%d frames", GST_VIDEO_INFO_WIDTH (&info),
              GST_VIDEO_INFO_HEIGHT (&info)), ("g_try_malloc() failed"));
      return FALSE;
    }
    self->plane_size = size;
  }
  self->info = info;
  self->have_info = TRUE;
  period = gst_util_uint64_scale (GST_SECOND, GST_VIDEO_INFO_FPS_D (&info),
      GST_VIDEO_INFO_FPS_N (&info));
  GST_OBJECT_LOCK (self);
  period_changed = period != self->frame_period;
  self->frame_period = period;
  GST_OBJECT_UNLOCK (self);
  /* A live pipeline may have asked for the latency before the caps were
   * known (the query then fails): it asks again. */
  if (period_changed && gst_base_src_is_live (src))
    gst_element_post_message (GST_ELEMENT (src),
        gst_message_new_latency (GST_OBJECT (src)));
  /* GstBaseSrc allocates output buffers of the block size. */
  gst_base_src_set_blocksize (src, GST_VIDEO_INFO_SIZE (&info));
  return TRUE;
}

/* Like a camera: a frame is ready a frame period after its exposure
 * started, and any amount of downstream buffering is fine. */
static gboolean
gst_reldisp_test_src_query (GstBaseSrc * src, GstQuery * query)
{
  GstRelDispTestSrc *self = GST_RELDISP_TEST_SRC (src);

  if (GST_QUERY_TYPE (query) == GST_QUERY_LATENCY) {
    GstClockTime period;

    GST_OBJECT_LOCK (self);
    period = self->frame_period;
    GST_OBJECT_UNLOCK (self);
    if (!GST_CLOCK_TIME_IS_VALID (period))
      return FALSE;
    gst_query_set_latency (query, gst_base_src_is_live (src), period,
        GST_CLOCK_TIME_NONE);
    GST_DEBUG_OBJECT (self, "latency %" GST_TIME_FORMAT,
        GST_TIME_ARGS (period));
    return TRUE;
  }
  return GST_BASE_SRC_CLASS (parent_class)->query (src, query);
}

static gboolean
gst_reldisp_test_src_is_seekable (GstBaseSrc * src)
{
  return !gst_base_src_is_live (src);
}

static gboolean
gst_reldisp_test_src_do_seek (GstBaseSrc * src, GstSegment * segment)
{
  GstRelDispTestSrc *self = GST_RELDISP_TEST_SRC (src);
  GstClockTime position = segment->position;

  segment->time = segment->start;
  if (self->have_info)
    self->n_frames = gst_util_uint64_scale_ceil (position,
        GST_VIDEO_INFO_FPS_N (&self->info),
        GST_VIDEO_INFO_FPS_D (&self->info) * GST_SECOND);
  else
    self->n_frames = 0;
  return TRUE;
}

static void
gst_reldisp_test_src_get_times (GstBaseSrc * src, GstBuffer * buffer,
    GstClockTime * start, GstClockTime * end)
{
  /* Live: sync each frame on the clock like a camera. */
  if (gst_base_src_is_live (src)) {
    GstClockTime pts = GST_BUFFER_PTS (buffer);

    *start = pts;
    *end = GST_BUFFER_DURATION_IS_VALID (buffer) ?
        pts + GST_BUFFER_DURATION (buffer) : GST_CLOCK_TIME_NONE;
  } else {
    *start = *end = GST_CLOCK_TIME_NONE;
  }
}

/* Writes luma plus a tint per surface into any of the source formats. */
static void
write_frame (GstVideoFrame * frame, const guint8 * luma,
    const guint8 * surface, gint width)
{
  /* Chroma per surface: the wall warm grey, the figures red and blue. */
  static const guint8 tint_u[] = { 124, 108, 152 };
  static const guint8 tint_v[] = { 132, 156, 112 };
  const GstVideoFormatInfo *finfo = frame->info.finfo;
  gboolean rgb = GST_VIDEO_FORMAT_INFO_IS_RGB (finfo);
  guint comp;

  for (comp = 0; comp < GST_VIDEO_FORMAT_INFO_N_COMPONENTS (finfo); comp++) {
    guint8 *data = GST_VIDEO_FRAME_COMP_DATA (frame, comp);
    gint stride = GST_VIDEO_FRAME_COMP_STRIDE (frame, comp);
    gint pstride = GST_VIDEO_FRAME_COMP_PSTRIDE (frame, comp);
    gint cw = GST_VIDEO_FRAME_COMP_WIDTH (frame, comp);
    gint ch = GST_VIDEO_FRAME_COMP_HEIGHT (frame, comp);
    gint ws = GST_VIDEO_FORMAT_INFO_W_SUB (finfo, comp);
    gint hs = GST_VIDEO_FORMAT_INFO_H_SUB (finfo, comp);
    gint x, y;

    for (y = 0; y < ch; y++) {
      guint8 *row = data + (gsize) y * stride;
      gsize src_row = (gsize) (y << hs) * width;

      for (x = 0; x < cw; x++) {
        gsize i = src_row + (x << ws);
        gint id = MIN (surface[i], 2);
        gint value;

        if (comp == 3) {
          value = 255;
        } else if (!rgb) {
          value = comp == 0 ? luma[i] : comp == 1 ? tint_u[id] : tint_v[id];
        } else {
          /* BT.601 full range from the luma and the surface's tint. */
          gdouble yv = luma[i], u = tint_u[id] - 128.0, v = tint_v[id] - 128.0;
          gdouble c = comp == 0 ? yv + 1.402 * v :
              comp == 1 ? yv - 0.344 * u - 0.714 * v : yv + 1.772 * u;
          value = CLAMP ((gint) lround (c), 0, 255);
        }
        row[x * pstride] = value;
      }
    }
  }
}

static GstStructure *
truth_structure (const ReldispSceneTruth * truth, GstClockTime timestamp)
{
  GstStructure *s = gst_structure_new ("reldisp-truth",
      "timestamp", G_TYPE_UINT64, timestamp,
      "brightness", G_TYPE_DOUBLE, truth->brightness,
      "n-figures", G_TYPE_INT, truth->n_figures,
      "band-disparity", G_TYPE_DOUBLE, truth->band_disparity, NULL);
  GValue list = G_VALUE_INIT;
  gint i;

  g_value_init (&list, GST_TYPE_LIST);
  for (i = 0; i < truth->n_figures; i++) {
    const ReldispFigureTruth *f = &truth->figures[i];
    GValue v = G_VALUE_INIT;
    GstStructure *fs = gst_structure_new ("figure",
        "depth", G_TYPE_DOUBLE, f->depth,
        "disparity", G_TYPE_DOUBLE, f->disparity,
        "leftmost-disparity", G_TYPE_DOUBLE, f->leftmost_disparity,
        "rightmost-disparity", G_TYPE_DOUBLE, f->rightmost_disparity,
        "leftmost-depth", G_TYPE_DOUBLE, f->leftmost_depth,
        "rightmost-depth", G_TYPE_DOUBLE, f->rightmost_depth,
        "id", G_TYPE_INT, f->id,
        "within-both-views", G_TYPE_BOOLEAN, f->within_both_views,
        "occluded", G_TYPE_BOOLEAN, f->occluded, NULL);

    if (i == 0) {
      gst_structure_set (s,
          "depth", G_TYPE_DOUBLE, f->depth,
          "disparity", G_TYPE_DOUBLE, f->disparity,
          "leftmost-disparity", G_TYPE_DOUBLE, f->leftmost_disparity,
          "rightmost-disparity", G_TYPE_DOUBLE, f->rightmost_disparity,
          "leftmost-depth", G_TYPE_DOUBLE, f->leftmost_depth,
          "rightmost-depth", G_TYPE_DOUBLE, f->rightmost_depth, NULL);
    }
    g_value_init (&v, GST_TYPE_STRUCTURE);
    g_value_take_boxed (&v, fs);
    gst_value_list_append_and_take_value (&list, &v);
  }
  gst_structure_take_value (s, "figures", &list);
  return s;
}

static GstFlowReturn
gst_reldisp_test_src_fill (GstPushSrc * src, GstBuffer * buffer)
{
  GstRelDispTestSrc *self = GST_RELDISP_TEST_SRC (src);
  GstVideoInfo *info = &self->info;
  gint width = GST_VIDEO_INFO_WIDTH (info);
  gint height = GST_VIDEO_INFO_HEIGHT (info);
  gint fps_n = GST_VIDEO_INFO_FPS_N (info), fps_d = GST_VIDEO_INFO_FPS_D (info);
  GstClockTime pts, next;
  ReldispCamera view;
  gboolean post, stamp_exposure;
  gint64 time_offset;
  ReldispSceneTruth truth;
  ReldispStatus status;
  GstVideoFrame frame;
  GstStructure *s;
  GstCustomMeta *meta;
  gdouble t;

  if (!self->have_info || !self->scene)
    return GST_FLOW_NOT_NEGOTIATED;

  GST_OBJECT_LOCK (self);
  view = self->settings.view;
  post = self->settings.post_messages;
  time_offset = self->settings.time_offset;
  stamp_exposure = self->settings.stamp_exposure;
  GST_OBJECT_UNLOCK (self);

  /* Live, like a camera: a frame whose time passed more than a frame period
   * ago is gone (the camera dropped it while the pipeline was late), so
   * the next one delivered is the one being exposed now. */
  if (gst_base_src_is_live (GST_BASE_SRC (src))) {
    GstClockTime now =
        gst_element_get_current_running_time (GST_ELEMENT (self));

    if (GST_CLOCK_TIME_IS_VALID (now)) {
      guint64 current = gst_util_uint64_scale (now, fps_n, fps_d * GST_SECOND);

      if (current > self->n_frames + 1) {
        GST_DEBUG_OBJECT (self, "late: frames %" G_GUINT64_FORMAT " to %"
            G_GUINT64_FORMAT " dropped", self->n_frames, current - 1);
        self->n_frames = current;
      }
    }
  }

  /* The time of a frame is fixed by its number, both views agree, and a
   * free-running camera exposes time_offset after it. */
  pts = gst_util_uint64_scale (self->n_frames, fps_d * GST_SECOND, fps_n);
  next = gst_util_uint64_scale (self->n_frames + 1, fps_d * GST_SECOND, fps_n);
  t = (gdouble) self->n_frames * fps_d / fps_n + time_offset * 1e-9;
  if (stamp_exposure) {
    pts += time_offset;
    next += time_offset;
  }

  status = reldisp_scene_render (self->scene, view, t, width, height,
      self->luma, width, self->surface, width);
  if (status == RELDISP_OK)
    status = reldisp_scene_truth (self->scene, t, width, height, &truth);
  if (status != RELDISP_OK) {
    GST_ELEMENT_ERROR (self, STREAM, FAILED,
        ("Could not render the synthetic frame: %s",
            reldisp_scene_last_error (self->scene)),
        ("reldisp_scene_render() returned %s",
            reldisp_status_to_string (status)));
    return GST_FLOW_ERROR;
  }
  if (!gst_video_frame_map (&frame, info, buffer, GST_MAP_WRITE)) {
    GST_ELEMENT_ERROR (self, STREAM, FAILED, ("Could not write the frame"),
        ("gst_video_frame_map() failed on the output buffer"));
    return GST_FLOW_ERROR;
  }
  write_frame (&frame, self->luma, self->surface, width);
  gst_video_frame_unmap (&frame);

  GST_BUFFER_PTS (buffer) = pts;
  GST_BUFFER_DTS (buffer) = GST_CLOCK_TIME_NONE;
  GST_BUFFER_DURATION (buffer) = next - pts;
  GST_BUFFER_OFFSET (buffer) = self->n_frames;
  GST_BUFFER_OFFSET_END (buffer) = self->n_frames + 1;
  self->n_frames++;

  s = truth_structure (&truth, pts);
  meta = gst_buffer_add_custom_meta (buffer, GST_RELDISP_TRUTH_META_NAME);
  if (meta) {
    GstStructure *ms = gst_custom_meta_get_structure (meta);
    guint i, n = gst_structure_n_fields (s);

    gst_structure_set_name (ms, "reldisp-truth");
    for (i = 0; i < n; i++) {
      const gchar *name = gst_structure_nth_field_name (s, i);

      gst_structure_set_value (ms, name, gst_structure_get_value (s, name));
    }
  }
  if (post) {
    gst_structure_set_name (s, "reldisptestsrc");
    gst_element_post_message (GST_ELEMENT (self),
        gst_message_new_element (GST_OBJECT (self), s));
  } else {
    gst_structure_free (s);
  }
  return GST_FLOW_OK;
}
