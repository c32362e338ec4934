/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * Shared by the reldisp element tests: two harnesses on one element, a
 * synthetic moving rectangle in any format, and bus message helpers.
 */

#ifndef RELDISP_TEST_HELPERS_H
#define RELDISP_TEST_HELPERS_H

#include <math.h>
#include <string.h>

#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>

#include <gst/reldisp/reldisp.h>

#define WIDTH 160
#define HEIGHT 120
#define FRAME_NS (GST_SECOND / 30)
/* The aggregator's own output times at 30 fps. */
#define T(i) gst_util_uint64_scale ((i), GST_SECOND, 30)
#define DUR(i, n) (T ((i) + (n)) - T (i))
#define BACKGROUND 60.0
#define FOREGROUND 160.0
#define DISPARITY 10.0

/* Flat synthetic frames have exact edges; 0.25 px is the core's edge
 * accuracy requirement. */
#define EDGE_TOLERANCE 0.25
/* Converting to subsampled or limited-range formats rounds the edge pixels
 * once more. */
#define FORMAT_TOLERANCE 0.35

typedef struct
{
  GstHarness *left;
  GstHarness *right;
  GstBus *bus;
} Stereo;

static G_GNUC_UNUSED Stereo
stereo_new (gboolean live)
{
  Stereo st;
  GstPad *pad;

  st.left = gst_harness_new_with_padnames ("reldisp", "sink_left", "src");
  st.right = gst_harness_new_with_element (st.left->element, NULL, NULL);
  pad = gst_element_get_static_pad (st.left->element, "sink_right");
  gst_harness_add_element_sink_pad (st.right, pad);
  gst_object_unref (pad);
  gst_harness_set_live (st.left, live);
  gst_harness_set_live (st.right, live);
  st.bus = gst_bus_new ();
  gst_element_set_bus (st.left->element, st.bus);
  return st;
}

static G_GNUC_UNUSED void
stereo_free (Stereo * st)
{
  gst_element_set_bus (st->left->element, NULL);
  gst_object_unref (st->bus);
  gst_harness_teardown (st->right);
  gst_harness_teardown (st->left);
}

static G_GNUC_UNUSED void
stereo_set_caps (Stereo * st, const gchar * left_format,
    const gchar * right_format, gint width, gint height, gint fps_left,
    gint fps_right)
{
  gchar *l = g_strdup_printf ("video/x-raw,format=%s,width=%d,height=%d,"
      "framerate=%d/1", left_format, width, height, fps_left);
  gchar *r = g_strdup_printf ("video/x-raw,format=%s,width=%d,height=%d,"
      "framerate=%d/1", right_format, width, height, fps_right);

  gst_harness_set_src_caps_str (st->left, l);
  gst_harness_set_src_caps_str (st->right, r);
  g_free (l);
  g_free (r);
}

/* Column edges of the moving rectangle in the right camera at frame i. */
static G_GNUC_UNUSED gdouble
rect_x (gint i)
{
  return 40.0 + 5.0 * i;
}

static G_GNUC_UNUSED gdouble
overlap (gdouble a0, gdouble a1, gdouble b0, gdouble b1)
{
  return MAX (0.0, MIN (a1, b1) - MAX (a0, b0));
}

/* A flat frame with a brighter rectangle whose edges blend by area. */
static G_GNUC_UNUSED GstBuffer *
render_gray (gint width, gint height, gdouble x0, gdouble x1, gdouble y0,
    gdouble y1)
{
  GstBuffer *buf = gst_buffer_new_allocate (NULL, (gsize) width * height,
      NULL);
  GstMapInfo map;
  gint x, y;

  gst_buffer_map (buf, &map, GST_MAP_WRITE);
  for (y = 0; y < height; y++) {
    gdouble cy = overlap (y, y + 1, y0, y1);

    for (x = 0; x < width; x++) {
      gdouble c = cy * overlap (x, x + 1, x0, x1);

      map.data[y * width + x] =
          (guint8) lround (BACKGROUND + c * (FOREGROUND - BACKGROUND));
    }
  }
  gst_buffer_unmap (buf, &map);
  return buf;
}

static G_GNUC_UNUSED GstBuffer *
convert_gray (GstBuffer * gray, gint width, gint height, GstVideoFormat format)
{
  GstVideoInfo in_info, out_info;
  GstVideoFrame in_frame, out_frame;
  GstVideoConverter *conv;
  GstBuffer *out;

  gst_video_info_set_format (&in_info, GST_VIDEO_FORMAT_GRAY8, width, height);
  if (format == GST_VIDEO_FORMAT_GRAY8)
    return gst_buffer_ref (gray);
  gst_video_info_set_format (&out_info, format, width, height);
  out = gst_buffer_new_allocate (NULL, GST_VIDEO_INFO_SIZE (&out_info), NULL);
  conv = gst_video_converter_new (&in_info, &out_info, NULL);
  fail_unless (conv != NULL);
  fail_unless (gst_video_frame_map (&in_frame, &in_info, gray, GST_MAP_READ));
  fail_unless (gst_video_frame_map (&out_frame, &out_info, out,
          GST_MAP_WRITE));
  gst_video_converter_frame (conv, &in_frame, &out_frame);
  gst_video_frame_unmap (&in_frame);
  gst_video_frame_unmap (&out_frame);
  gst_video_converter_free (conv);
  return out;
}

static G_GNUC_UNUSED GstBuffer *
make_frame (gint camera, gint i, GstVideoFormat format, gint width,
    gint height, GstClockTime pts, GstClockTime duration)
{
  gdouble shift = camera == 0 ? DISPARITY : 0.0;
  GstBuffer *gray = render_gray (width, height, rect_x (i) + shift,
      rect_x (i) + 30 + shift, 30, 80);
  GstBuffer *buf = convert_gray (gray, width, height, format);

  gst_buffer_unref (gray);
  buf = gst_buffer_make_writable (buf);
  GST_BUFFER_PTS (buf) = pts;
  GST_BUFFER_DURATION (buf) = duration;
  return buf;
}

static G_GNUC_UNUSED void
push_pair (Stereo * st, gint i, GstVideoFormat left_format,
    GstVideoFormat right_format)
{
  fail_unless_equals_int (gst_harness_push (st->left, make_frame (0, i,
              left_format, WIDTH, HEIGHT, T (i), DUR (i, 1))),
      GST_FLOW_OK);
  fail_unless_equals_int (gst_harness_push (st->right, make_frame (1, i,
              right_format, WIDTH, HEIGHT, T (i), DUR (i, 1))),
      GST_FLOW_OK);
}

/* The next "reldisp" element message on the bus; NULL when there is none. */
static G_GNUC_UNUSED GstStructure *
pop_reldisp_message (GstBus * bus)
{
  GstMessage *msg;

  while ((msg = gst_bus_pop_filtered (bus, GST_MESSAGE_ELEMENT))) {
    const GstStructure *s = gst_message_get_structure (msg);

    if (s && gst_structure_has_name (s, "reldisp")) {
      GstStructure *copy = gst_structure_copy (s);

      gst_message_unref (msg);
      return copy;
    }
    gst_message_unref (msg);
  }
  return NULL;
}

static G_GNUC_UNUSED gdouble
box_value (const GstStructure * s, const gchar * field, guint index)
{
  const GValue *array = gst_structure_get_value (s, field);

  fail_unless (array != NULL, "no %s field", field);
  fail_unless (GST_VALUE_HOLDS_ARRAY (array));
  fail_unless_equals_int (gst_value_array_get_size (array), 4);
  return g_value_get_double (gst_value_array_get_value (array, index));
}

static G_GNUC_UNUSED gdouble
get_double (const GstStructure * s, const gchar * field)
{
  gdouble v = NAN;

  fail_unless (gst_structure_get_double (s, field, &v), "no %s field", field);
  return v;
}

static G_GNUC_UNUSED gboolean
get_boolean (const GstStructure * s, const gchar * field)
{
  gboolean v = FALSE;

  fail_unless (gst_structure_get_boolean (s, field, &v), "no %s", field);
  return v;
}

#define assert_close(a, b, tol) \
  fail_unless (fabs ((a) - (b)) <= (tol), "%s = %f, expected %f +- %f", \
      #a, (double) (a), (double) (b), (double) (tol))

static G_GNUC_UNUSED guint
count_roi (GstBuffer * buf, const gchar * type)
{
  gpointer state = NULL;
  GstMeta *meta;
  guint n = 0;

  while ((meta = gst_buffer_iterate_meta_filtered (buf, &state,
              GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
    GstVideoRegionOfInterestMeta *roi = (GstVideoRegionOfInterestMeta *) meta;

    if (roi->roi_type == g_quark_from_string (type))
      n++;
  }
  return n;
}

/* Runs a pipeline to EOS (at most 60 s between messages); any error fails
 * the test.  on_element is handed every element message's structure,
 * on_warning every warning's text, with data (either may be NULL). */
static G_GNUC_UNUSED void
run_pipeline_to_eos (GstElement * pipeline,
    void (*on_element) (const GstStructure * s, gpointer data),
    void (*on_warning) (const gchar * text, gpointer data), gpointer data)
{
  GstBus *bus = gst_element_get_bus (pipeline);
  gboolean done = FALSE;

  fail_unless (gst_element_set_state (pipeline, GST_STATE_PLAYING) !=
      GST_STATE_CHANGE_FAILURE);
  while (!done) {
    GstMessage *msg = gst_bus_timed_pop (bus, 60 * GST_SECOND);
    GError *err = NULL;
    gchar *debug = NULL;

    fail_unless (msg != NULL, "no message within 60 s");
    switch (GST_MESSAGE_TYPE (msg)) {
      case GST_MESSAGE_ELEMENT:
        if (on_element && gst_message_get_structure (msg))
          on_element (gst_message_get_structure (msg), data);
        break;
      case GST_MESSAGE_WARNING:
        gst_message_parse_warning (msg, &err, &debug);
        if (on_warning) {
          gchar *text = g_strdup_printf ("%s (%s)", err->message, debug);

          on_warning (text, data);
          g_free (text);
        }
        g_clear_error (&err);
        g_free (debug);
        break;
      case GST_MESSAGE_ERROR:
        gst_message_parse_error (msg, &err, &debug);
        fail ("error: %s (%s)", err->message, debug);
        break;
      case GST_MESSAGE_EOS:
        done = TRUE;
        break;
      default:
        break;
    }
    gst_message_unref (msg);
  }
  gst_element_set_state (pipeline, GST_STATE_NULL);
  gst_object_unref (bus);
}

#endif /* RELDISP_TEST_HELPERS_H */
