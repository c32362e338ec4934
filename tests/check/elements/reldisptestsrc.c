/* SPDX-License-Identifier: LGPL-2.1-or-later */

#include <math.h>
#include <string.h>

#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>

static GstHarness *
source (const gchar * description, const gchar * caps)
{
  GstHarness *h = gst_harness_new_parse (description);

  gst_harness_set_sink_caps_str (h, caps);
  gst_harness_play (h);
  return h;
}

static GstBuffer *
nth_buffer (GstHarness * h, guint n)
{
  GstBuffer *buf = NULL;
  guint i;

  for (i = 0; i <= n; i++) {
    if (buf)
      gst_buffer_unref (buf);
    buf = gst_harness_pull (h);
    fail_unless (buf != NULL);
  }
  return buf;
}

static gboolean
same_bytes (GstBuffer * a, GstBuffer * b)
{
  GstMapInfo ma, mb;
  gboolean same;

  gst_buffer_map (a, &ma, GST_MAP_READ);
  gst_buffer_map (b, &mb, GST_MAP_READ);
  same = ma.size == mb.size && memcmp (ma.data, mb.data, ma.size) == 0;
  gst_buffer_unmap (a, &ma);
  gst_buffer_unmap (b, &mb);
  return same;
}

#define CAPS "video/x-raw,format=I420,width=320,height=240,framerate=30/1"

/* The frame depends only on its time: two sources agree byte for byte. */
GST_START_TEST (test_same_time_same_bytes)
{
  GstHarness *a = source ("reldisptestsrc view=left noise=2 flicker=0.1", CAPS);
  GstHarness *b = source ("reldisptestsrc view=left noise=2 flicker=0.1", CAPS);
  GstHarness *r = source ("reldisptestsrc view=right noise=2 flicker=0.1",
      CAPS);
  GstBuffer *fa = nth_buffer (a, 4), *fb = nth_buffer (b, 4);
  GstBuffer *fr = nth_buffer (r, 4), *next = nth_buffer (a, 0);

  fail_unless_equals_uint64 (GST_BUFFER_PTS (fa),
      gst_util_uint64_scale (4, GST_SECOND, 30));
  fail_unless_equals_uint64 (GST_BUFFER_PTS (fa), GST_BUFFER_PTS (fr));
  fail_unless (same_bytes (fa, fb));
  fail_if (same_bytes (fa, fr));
  fail_if (same_bytes (fa, next));
  gst_buffer_unref (fa);
  gst_buffer_unref (fb);
  gst_buffer_unref (fr);
  gst_buffer_unref (next);
  gst_harness_teardown (a);
  gst_harness_teardown (b);
  gst_harness_teardown (r);
}

GST_END_TEST;

GST_START_TEST (test_every_format_with_truth)
{
  const gchar *formats[] = { "I420", "YV12", "NV12", "NV21", "GRAY8", "YUY2",
    "UYVY", "RGBx", "BGRx", "xRGB", "xBGR", "RGBA", "BGRA", "ARGB", "ABGR",
    "RGB", "BGR"
  };
  guint i;

  for (i = 0; i < G_N_ELEMENTS (formats); i++) {
    gchar *caps = g_strdup_printf ("video/x-raw,format=%s,width=161,"
        "height=121,framerate=25/1", formats[i]);
    GstHarness *h = source ("reldisptestsrc scenario=stand distance=2", caps);
    GstBuffer *buf = nth_buffer (h, 1);
    GstVideoInfo info;
    GstCustomMeta *meta;
    const GstStructure *s;
    gdouble depth = 0, disparity = 0;
    gdouble focal = (161 / 2.0) / tan (30.0 * G_PI / 180.0);

    gst_video_info_set_format (&info, gst_video_format_from_string
        (formats[i]), 161, 121);
    fail_unless_equals_int (gst_buffer_get_size (buf),
        GST_VIDEO_INFO_SIZE (&info));
    meta = gst_buffer_get_custom_meta (buf, "GstRelDispTruthMeta");
    fail_unless (meta != NULL, "%s: no truth meta", formats[i]);
    s = gst_custom_meta_get_structure (meta);
    fail_unless (gst_structure_get_double (s, "depth", &depth));
    fail_unless (gst_structure_get_double (s, "disparity", &disparity));
    fail_unless (fabs (depth - 2.0) < 1e-9);
    fail_unless (fabs (disparity - focal * 0.08 / 2.0) < 1e-6, "%f", disparity);
    gst_buffer_unref (buf);
    gst_harness_teardown (h);
    g_free (caps);
  }
}

GST_END_TEST;

GST_START_TEST (test_truth_messages_and_live)
{
  GError *error = NULL;
  GstElement *pipeline = gst_parse_launch ("reldisptestsrc is-live=true "
      "post-messages=true scenario=two num-buffers=10 ! "
      "video/x-raw,width=160,height=120 ! fakesink sync=true", &error);
  GstBus *bus = gst_element_get_bus (pipeline);
  GstMessage *msg;
  gint truths = 0;
  gboolean eos = FALSE;

  gst_element_set_state (pipeline, GST_STATE_PLAYING);
  while (!eos && (msg = gst_bus_timed_pop_filtered (bus, 10 * GST_SECOND,
              GST_MESSAGE_EOS | GST_MESSAGE_ERROR | GST_MESSAGE_ELEMENT))) {
    const GstStructure *s = gst_message_get_structure (msg);

    fail_if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR);
    if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_EOS) {
      eos = TRUE;
    } else if (gst_structure_has_name (s, "reldisptestsrc")) {
      const GValue *figures = gst_structure_get_value (s, "figures");
      gint n = 0;

      fail_unless (gst_structure_get_int (s, "n-figures", &n));
      fail_unless_equals_int (n, 2);
      fail_unless (GST_VALUE_HOLDS_LIST (figures));
      fail_unless_equals_int (gst_value_list_get_size (figures), 2);
      truths++;
    }
    gst_message_unref (msg);
  }
  fail_unless (eos);
  fail_unless_equals_int (truths, 10);
  gst_element_set_state (pipeline, GST_STATE_NULL);
  gst_object_unref (bus);
  gst_object_unref (pipeline);
}

GST_END_TEST;

static Suite *
reldisptestsrc_suite (void)
{
  Suite *s = suite_create ("reldisptestsrc");
  TCase *tc = tcase_create ("general");

  suite_add_tcase (s, tc);
  tcase_add_test (tc, test_same_time_same_bytes);
  tcase_add_test (tc, test_every_format_with_truth);
  tcase_add_test (tc, test_truth_messages_and_live);
  return s;
}

GST_CHECK_MAIN (reldisptestsrc);
