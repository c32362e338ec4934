/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * Tests of the reldisp element: two harnesses on one element (one per sink
 * pad) for buffer-level checks, and pipelines with bus assertions.
 */

#include "reldisp-helpers.h"

/* ------------------------------------------------------------------------ */

GST_START_TEST (test_measures_known_motion)
{
  Stereo st = stereo_new (FALSE);
  gint i;

  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);
  for (i = 0; i < 6; i++) {
    GstBuffer *out;
    GstRelDispMeta *meta;
    GstStructure *msg;
    GstCustomMeta *custom;

    push_pair (&st, i, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
    out = gst_harness_pull (st.left);
    fail_unless (out != NULL);
    fail_unless_equals_uint64 (GST_BUFFER_PTS (out), T (i));
    meta = gst_buffer_get_reldisp_meta (out);
    fail_unless (meta != NULL);
    msg = pop_reldisp_message (st.bus);
    fail_unless (msg != NULL);
    fail_unless_equals_uint64 (g_value_get_uint64 (gst_structure_get_value
            (msg, "timestamp")), T (i));
    fail_unless_equals_uint64 (g_value_get_uint64 (gst_structure_get_value
            (msg, "running-time")), T (i));
    fail_unless_equals_uint64 (g_value_get_uint64 (gst_structure_get_value
            (msg, "duration")), DUR (i, 1));
    fail_if (gst_structure_has_field (msg, "distance"));

    if (i == 0) {
      /* Nothing to difference against yet. */
      fail_if (meta->valid);
      fail_if (get_boolean (msg, "valid"));
      fail_unless_equals_string (gst_structure_get_string (msg, "state"),
          "first");
    } else {
      gdouble x0 = rect_x (i - 1), x1 = rect_x (i) + 30;

      fail_unless (meta->valid);
      assert_close (meta->disparity, DISPARITY, EDGE_TOLERANCE);
      assert_close (meta->leftmost_disparity, DISPARITY, EDGE_TOLERANCE);
      assert_close (meta->rightmost_disparity, DISPARITY, EDGE_TOLERANCE);
      assert_close (meta->relative_distance, (WIDTH / 2.0) / meta->disparity,
          1e-9);
      fail_if (meta->has_distance);
      assert_close (meta->right_box[0], x0, EDGE_TOLERANCE);
      assert_close (meta->right_box[2], x1, EDGE_TOLERANCE);
      assert_close (meta->left_box[0], x0 + DISPARITY, EDGE_TOLERANCE);
      assert_close (meta->right_box[1], 30.0, EDGE_TOLERANCE);
      assert_close (meta->right_box[3], 80.0, EDGE_TOLERANCE);
      fail_unless_equals_int (meta->camera_width, WIDTH);
      /* Side by side: the right view starts at WIDTH. */
      assert_close (meta->right_frame_box[0], x0 + WIDTH, EDGE_TOLERANCE);
      assert_close (meta->left_frame_box[0], x0 + DISPARITY, EDGE_TOLERANCE);

      fail_unless (get_boolean (msg, "valid"));
      fail_unless (get_boolean (msg, "leftmost-valid"));
      fail_unless (get_boolean (msg, "rightmost-valid"));
      assert_close (get_double (msg, "disparity"), meta->disparity, 1e-12);
      assert_close (get_double (msg, "relative-distance"),
          meta->relative_distance, 1e-12);
      assert_close (box_value (msg, "left-box", 0), meta->left_box[0], 1e-12);
      assert_close (box_value (msg, "right-box", 2), meta->right_box[2],
          1e-12);
      assert_close (get_double (msg, "vertical-offset"), 0.0, EDGE_TOLERANCE);
      fail_unless_equals_string (gst_structure_get_string (msg, "state"),
          "analysed");

      fail_unless_equals_int (count_roi (out, "reldisp-left"), 1);
      fail_unless_equals_int (count_roi (out, "reldisp-right"), 1);

      custom = gst_buffer_get_custom_meta (out, GST_RELDISP_CUSTOM_META_NAME);
      fail_unless (custom != NULL);
      assert_close (get_double (gst_custom_meta_get_structure (custom),
              "disparity"), meta->disparity, 1e-12);
    }
    gst_structure_free (msg);
    gst_buffer_unref (out);
  }
  stereo_free (&st);
}

GST_END_TEST;

GST_START_TEST (test_metric_distance)
{
  Stereo st = stereo_new (FALSE);
  GstBuffer *out;
  GstStructure *msg;
  GstRelDispMeta *meta;
  gdouble focal = (WIDTH / 2.0) / tan (30.0 * G_PI / 180.0);
  gint i;

  g_object_set (st.left->element, "baseline", 0.08, "hfov", 60.0,
      "disparity-offset", 0.5, NULL);
  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);
  for (i = 0; i < 3; i++) {
    push_pair (&st, i, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
    out = gst_harness_pull (st.left);
    msg = pop_reldisp_message (st.bus);
    fail_unless (msg != NULL);
    fail_unless (gst_structure_has_field (msg, "distance"));
    meta = gst_buffer_get_reldisp_meta (out);
    fail_unless (meta->has_distance);
    if (i > 0) {
      assert_close (meta->distance, focal * 0.08 / (meta->disparity + 0.5),
          1e-9);
      assert_close (get_double (msg, "distance"), meta->distance, 1e-12);
      assert_close (meta->relative_distance,
          (WIDTH / 2.0) / (meta->disparity + 0.5), 1e-9);
    }
    gst_structure_free (msg);
    gst_buffer_unref (out);
  }
  stereo_free (&st);
}

GST_END_TEST;

static const GstVideoFormat input_formats[] = {
  GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_I420, GST_VIDEO_FORMAT_YV12,
  GST_VIDEO_FORMAT_NV12, GST_VIDEO_FORMAT_NV21, GST_VIDEO_FORMAT_Y42B,
  GST_VIDEO_FORMAT_Y444, GST_VIDEO_FORMAT_YUY2, GST_VIDEO_FORMAT_UYVY,
  GST_VIDEO_FORMAT_RGB, GST_VIDEO_FORMAT_BGR, GST_VIDEO_FORMAT_RGBx,
  GST_VIDEO_FORMAT_BGRx, GST_VIDEO_FORMAT_xRGB, GST_VIDEO_FORMAT_xBGR,
  GST_VIDEO_FORMAT_RGBA, GST_VIDEO_FORMAT_BGRA, GST_VIDEO_FORMAT_ARGB,
  GST_VIDEO_FORMAT_ABGR,
};

static void
check_formats (GstVideoFormat left_format, GstVideoFormat right_format)
{
  Stereo st = stereo_new (FALSE);
  gint i;

  stereo_set_caps (&st, gst_video_format_to_string (left_format),
      gst_video_format_to_string (right_format), WIDTH, HEIGHT, 30, 30);
  for (i = 0; i < 4; i++) {
    GstBuffer *out;
    GstRelDispMeta *meta;

    push_pair (&st, i, left_format, right_format);
    out = gst_harness_pull (st.left);
    fail_unless (out != NULL);
    meta = gst_buffer_get_reldisp_meta (out);
    fail_unless (meta != NULL);
    if (i > 0) {
      fail_unless (meta->valid, "not valid with %s + %s",
          gst_video_format_to_string (left_format),
          gst_video_format_to_string (right_format));
      assert_close (meta->disparity, DISPARITY, FORMAT_TOLERANCE);
      assert_close (meta->left_box[0], rect_x (i - 1) + DISPARITY,
          FORMAT_TOLERANCE);
    }
    gst_buffer_unref (out);
  }
  stereo_free (&st);
}

GST_START_TEST (test_every_input_format)
{
  guint i;

  for (i = 0; i < G_N_ELEMENTS (input_formats); i++)
    check_formats (input_formats[i], input_formats[i]);
}

GST_END_TEST;

GST_START_TEST (test_mixed_input_formats)
{
  check_formats (GST_VIDEO_FORMAT_I420, GST_VIDEO_FORMAT_YUY2);
  check_formats (GST_VIDEO_FORMAT_NV12, GST_VIDEO_FORMAT_BGRx);
  check_formats (GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_UYVY);
}

GST_END_TEST;

/* The output picture for each output mode, without annotation, is the
 * inputs placed where the mode says. */
GST_START_TEST (test_output_modes)
{
  const gchar *modes[] = { "side-by-side", "left", "right", "motion" };
  const gint widths[] = { 2 * WIDTH, WIDTH, WIDTH, 2 * WIDTH };
  guint m;

  for (m = 0; m < G_N_ELEMENTS (modes); m++) {
    Stereo st = stereo_new (FALSE);
    GstBuffer *out = NULL, *inputs[2];
    GstVideoInfo info;
    GstCaps *caps;
    GstMapInfo map, in_map[2];
    gint i, y;

    gst_util_set_object_arg (G_OBJECT (st.left->element), "output", modes[m]);
    g_object_set (st.left->element, "annotate", FALSE, NULL);
    gst_harness_set_sink_caps_str (st.left, "video/x-raw,format=GRAY8");
    stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);
    for (i = 0; i < 3; i++) {
      if (out)
        gst_buffer_unref (out);
      push_pair (&st, i, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
      out = gst_harness_pull (st.left);
    }
    caps = gst_pad_get_current_caps (st.left->sinkpad);
    fail_unless (gst_video_info_from_caps (&info, caps));
    gst_caps_unref (caps);
    fail_unless_equals_int (GST_VIDEO_INFO_WIDTH (&info), widths[m]);
    fail_unless_equals_int (GST_VIDEO_INFO_HEIGHT (&info), HEIGHT);

    inputs[0] = make_frame (0, 2, GST_VIDEO_FORMAT_GRAY8, WIDTH, HEIGHT, 0, 0);
    inputs[1] = make_frame (1, 2, GST_VIDEO_FORMAT_GRAY8, WIDTH, HEIGHT, 0, 0);
    gst_buffer_map (out, &map, GST_MAP_READ);
    gst_buffer_map (inputs[0], &in_map[0], GST_MAP_READ);
    gst_buffer_map (inputs[1], &in_map[1], GST_MAP_READ);
    for (y = 0; y < HEIGHT; y++) {
      const guint8 *row = map.data + y * GST_VIDEO_INFO_PLANE_STRIDE (&info, 0);
      const guint8 *l = in_map[0].data + y * WIDTH;
      const guint8 *r = in_map[1].data + y * WIDTH;

      switch (m) {
        case 0:
          fail_unless (memcmp (row, l, WIDTH) == 0);
          fail_unless (memcmp (row + WIDTH, r, WIDTH) == 0);
          break;
        case 1:
          fail_unless (memcmp (row, l, WIDTH) == 0);
          break;
        case 2:
          fail_unless (memcmp (row, r, WIDTH) == 0);
          break;
        case 3:{
          gint x;

          for (x = 0; x < 2 * WIDTH; x++)
            fail_unless (row[x] == 0 || row[x] == 255);
          break;
        }
      }
    }
    if (m == 3) {
      /* Moving at the rectangle's new right edge in both masks, still in
       * the corners. */
      gint xr = (gint) rect_x (2) + 28;
      const guint8 *row = map.data + 55 * GST_VIDEO_INFO_PLANE_STRIDE (&info,
          0);

      fail_unless_equals_int (row[xr + (gint) DISPARITY], 255);
      fail_unless_equals_int (row[WIDTH + xr], 255);
      fail_unless_equals_int (map.data[5], 0);
      fail_unless_equals_int (row[WIDTH + 5], 0);
    }
    gst_buffer_unmap (inputs[0], &in_map[0]);
    gst_buffer_unmap (inputs[1], &in_map[1]);
    gst_buffer_unmap (out, &map);
    gst_buffer_unref (inputs[0]);
    gst_buffer_unref (inputs[1]);

    /* The frame boxes follow the views. */
    {
      GstRelDispMeta *meta = gst_buffer_get_reldisp_meta (out);

      fail_unless (meta && meta->valid);
      if (m == 1) {
        fail_unless (meta->left_frame_box[0] >= 0);
        fail_unless (meta->right_frame_box[0] < 0);
        fail_unless_equals_int (count_roi (out, "reldisp-right"), 0);
      } else if (m == 2) {
        fail_unless (meta->left_frame_box[0] < 0);
        assert_close (meta->right_frame_box[0], meta->right_box[0], 1e-12);
      } else {
        assert_close (meta->right_frame_box[0], meta->right_box[0] + WIDTH,
            1e-12);
      }
    }
    gst_buffer_unref (out);
    stereo_free (&st);
  }
}

GST_END_TEST;

static const gchar *output_formats[] = {
  "I420", "YV12", "NV12", "NV21", "Y42B", "Y444", "GRAY8", "YUY2", "UYVY",
  "RGB", "BGR", "RGBx", "BGRx", "xRGB", "xBGR", "RGBA", "BGRA", "ARGB", "ABGR",
};

static GstBuffer *
third_output (const gchar * format, gboolean annotate, GstVideoInfo * info)
{
  Stereo st = stereo_new (FALSE);
  GstBuffer *out = NULL;
  gchar *caps_str = g_strdup_printf ("video/x-raw,format=%s", format);
  GstCaps *caps;
  gint i;

  g_object_set (st.left->element, "annotate", annotate, NULL);
  gst_harness_set_sink_caps_str (st.left, caps_str);
  g_free (caps_str);
  stereo_set_caps (&st, "I420", "I420", WIDTH, HEIGHT, 30, 30);
  for (i = 0; i < 3; i++) {
    if (out)
      gst_buffer_unref (out);
    push_pair (&st, i, GST_VIDEO_FORMAT_I420, GST_VIDEO_FORMAT_I420);
    out = gst_harness_pull (st.left);
  }
  caps = gst_pad_get_current_caps (st.left->sinkpad);
  fail_unless (gst_video_info_from_caps (info, caps));
  gst_caps_unref (caps);
  stereo_free (&st);
  return out;
}

/* Annotations change the picture in every output format, and where they
 * should: on the column of the left-most extremity, away from the box. */
GST_START_TEST (test_annotation_every_output_format)
{
  guint f;

  for (f = 0; f < G_N_ELEMENTS (output_formats); f++) {
    GstVideoInfo info, plain_info;
    GstBuffer *annotated = third_output (output_formats[f], TRUE, &info);
    GstBuffer *plain = third_output (output_formats[f], FALSE, &plain_info);
    GstVideoFrame a, p;
    gint column = (gint) rect_x (1) + (gint) DISPARITY;
    gint comp = 0, y, changed = 0;
    gboolean packed_422 = g_str_equal (output_formats[f], "YUY2") ||
        g_str_equal (output_formats[f], "UYVY");

    fail_unless_equals_string (gst_video_format_to_string
        (GST_VIDEO_INFO_FORMAT (&info)), output_formats[f]);
    fail_unless (gst_video_frame_map (&a, &info, annotated, GST_MAP_READ));
    fail_unless (gst_video_frame_map (&p, &plain_info, plain, GST_MAP_READ));
    if (GST_VIDEO_INFO_IS_RGB (&info))
      comp = GST_VIDEO_COMP_G;
    /* Rows well below the box: only the extremity line is drawn there. */
    for (y = 100; y < HEIGHT; y++) {
      const guint8 *ra = (const guint8 *) GST_VIDEO_FRAME_COMP_DATA (&a, comp)
          + y * GST_VIDEO_FRAME_COMP_STRIDE (&a, comp);
      const guint8 *rp = (const guint8 *) GST_VIDEO_FRAME_COMP_DATA (&p, comp)
          + y * GST_VIDEO_FRAME_COMP_STRIDE (&p, comp);
      gint ps = GST_VIDEO_FRAME_COMP_PSTRIDE (&a, comp);

      /* Packed 4:2:2 is drawn a pair of pixels at a time: the line may
       * fall on the pair next to the column. */
      if (ra[column * ps] != rp[column * ps] || (packed_422 &&
              (ra[(column + 1) * ps] != rp[(column + 1) * ps] ||
                  ra[(column - 1) * ps] != rp[(column - 1) * ps])))
        changed++;
      /* Far from any annotation the picture is untouched. */
      fail_unless_equals_int (ra[(WIDTH - 20) * ps], rp[(WIDTH - 20) * ps]);
    }
    fail_unless (changed == HEIGHT - 100, "%s: the extremity line changed "
        "%d of %d rows", output_formats[f], changed, HEIGHT - 100);
    gst_video_frame_unmap (&a);
    gst_video_frame_unmap (&p);
    gst_buffer_unref (annotated);
    gst_buffer_unref (plain);
  }
}

GST_END_TEST;

/* The right camera runs at 15 fps, the left at 30: every other output frame
 * repeats the right camera's buffer.  A repeat is never differenced against
 * itself, and no disparity is made from it. */
GST_START_TEST (test_repeated_buffers)
{
  Stereo st = stereo_new (FALSE);
  gint i, valid = 0, stale = 0, outputs = 0;
  GstBuffer *out;

  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 15);
  /* One thread pushes both streams, so each right buffer goes in before the
   * left buffer that needs it to be known (a source thread per camera does
   * this by itself). */
  for (i = 0; i < 12; i++) {
    if (i == 0 || (i % 2 == 1 && i + 1 < 12)) {
      gint r = i == 0 ? 0 : i + 1;

      fail_unless_equals_int (gst_harness_push (st.right, make_frame (1, r,
                  GST_VIDEO_FORMAT_GRAY8, WIDTH, HEIGHT, T (r),
                  DUR (r, 2))), GST_FLOW_OK);
    }
    fail_unless_equals_int (gst_harness_push (st.left, make_frame (0, i,
                GST_VIDEO_FORMAT_GRAY8, WIDTH, HEIGHT, T (i),
                DUR (i, 1))), GST_FLOW_OK);
  }
  gst_harness_push_event (st.left, gst_event_new_eos ());
  gst_harness_push_event (st.right, gst_event_new_eos ());

  while ((out = gst_harness_try_pull (st.left)) || outputs < 12) {
    GstStructure *msg;
    const gchar *state;
    gint frame;

    if (!out)
      out = gst_harness_pull (st.left);
    fail_unless (out != NULL);
    frame = (gint) gst_util_uint64_scale_round (GST_BUFFER_PTS (out), 30,
        GST_SECOND);
    msg = pop_reldisp_message (st.bus);
    fail_unless (msg != NULL);
    state = gst_structure_get_string (msg, "state");
    if (frame % 2 == 1) {
      /* The right camera's frame is a repeat. */
      fail_unless_equals_string (state, "stale");
      fail_if (get_boolean (msg, "valid"));
      stale++;
    } else if (frame > 0) {
      /* Both cameras differenced over the same two frame periods. */
      fail_unless_equals_string (state, "analysed");
      fail_unless (get_boolean (msg, "valid"));
      assert_close (get_double (msg, "disparity"), DISPARITY, EDGE_TOLERANCE);
      assert_close (box_value (msg, "left-box", 0),
          rect_x (frame - 2) + DISPARITY, EDGE_TOLERANCE);
      assert_close (box_value (msg, "right-box", 0), rect_x (frame - 2),
          EDGE_TOLERANCE);
      valid++;
    }
    gst_structure_free (msg);
    gst_buffer_unref (out);
    outputs++;
  }
  fail_unless_equals_int (outputs, 12);
  fail_unless_equals_int (stale, 6);
  fail_unless_equals_int (valid, 5);
  stereo_free (&st);
}

GST_END_TEST;

/* EOS on one pad: the other goes on, its view alone, nothing measured; EOS
 * on both ends the output. */
GST_START_TEST (test_eos_one_then_both)
{
  Stereo st = stereo_new (FALSE);
  GstBuffer *out;
  GstEvent *event;
  gboolean got_eos = FALSE;
  gint i;

  gst_harness_set_sink_caps_str (st.left, "video/x-raw,format=GRAY8");
  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);
  for (i = 0; i < 3; i++) {
    GstStructure *msg;

    push_pair (&st, i, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
    gst_buffer_unref (gst_harness_pull (st.left));
    while ((msg = pop_reldisp_message (st.bus)))
      gst_structure_free (msg);
  }
  gst_harness_push_event (st.right, gst_event_new_eos ());
  for (i = 3; i < 6; i++) {
    GstStructure *msg;
    GstMapInfo map;

    fail_unless_equals_int (gst_harness_push (st.left, make_frame (0, i,
                GST_VIDEO_FORMAT_GRAY8, WIDTH, HEIGHT, T (i),
                DUR (i, 1))), GST_FLOW_OK);
    out = gst_harness_pull (st.left);
    fail_unless (out != NULL);
    fail_unless_equals_uint64 (GST_BUFFER_PTS (out), T (i));
    while ((msg = pop_reldisp_message (st.bus))) {
      fail_if (get_boolean (msg, "valid"));
      fail_unless_equals_string (gst_structure_get_string (msg, "state"),
          "stale");
      gst_structure_free (msg);
    }
    /* The right view is black. */
    gst_buffer_map (out, &map, GST_MAP_READ);
    fail_unless_equals_int (map.data[110 * 2 * WIDTH + WIDTH + 100], 16);
    gst_buffer_unmap (out, &map);
    gst_buffer_unref (out);
  }
  gst_harness_push_event (st.left, gst_event_new_eos ());
  while ((event = gst_harness_try_pull_event (st.left)) || !got_eos) {
    if (!event)
      event = gst_harness_pull_event (st.left);
    fail_unless (event != NULL);
    if (GST_EVENT_TYPE (event) == GST_EVENT_EOS)
      got_eos = TRUE;
    gst_event_unref (event);
  }
  fail_unless (got_eos);
  stereo_free (&st);
}

GST_END_TEST;

static void
flush_pad (GstHarness * h, guint32 seqnum, GstClockTime start)
{
  GstSegment segment;
  GstEvent *event;

  event = gst_event_new_flush_start ();
  gst_event_set_seqnum (event, seqnum);
  fail_unless (gst_harness_push_event (h, event));
  event = gst_event_new_flush_stop (TRUE);
  gst_event_set_seqnum (event, seqnum);
  fail_unless (gst_harness_push_event (h, event));
  gst_segment_init (&segment, GST_FORMAT_TIME);
  segment.start = start;
  segment.time = start;
  segment.position = start;
  event = gst_event_new_segment (&segment);
  gst_event_set_seqnum (event, seqnum);
  fail_unless (gst_harness_push_event (h, event));
}

/* A flush (what a flushing seek sends) resets the motion state: the first
 * frame after it is not differenced against one from before. */
GST_START_TEST (test_flush_resets)
{
  Stereo st = stereo_new (FALSE);
  GstStructure *msg;
  GstEvent *seek;
  guint32 seqnum;
  gint i;

  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);
  for (i = 0; i < 3; i++) {
    push_pair (&st, i, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
    gst_buffer_unref (gst_harness_pull (st.left));
  }
  while ((msg = pop_reldisp_message (st.bus)))
    gst_structure_free (msg);

  /* A flushing seek from downstream, answered by both sources with flushes
   * carrying its seqnum. */
  seek = gst_event_new_seek (1.0, GST_FORMAT_TIME, GST_SEEK_FLAG_FLUSH,
      GST_SEEK_TYPE_SET, T (10), GST_SEEK_TYPE_NONE, -1);
  seqnum = gst_event_get_seqnum (seek);
  fail_unless (gst_pad_push_event (st.left->sinkpad, seek));
  flush_pad (st.left, seqnum, T (10));
  flush_pad (st.right, seqnum, T (10));
  for (i = 10; i < 12; i++) {
    GstBuffer *out;

    push_pair (&st, i, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
    out = gst_harness_pull (st.left);
    fail_unless (out != NULL);
    msg = pop_reldisp_message (st.bus);
    fail_unless (msg != NULL);
    if (i == 10) {
      fail_unless_equals_string (gst_structure_get_string (msg, "state"),
          "first");
      fail_if (get_boolean (msg, "valid"));
    } else {
      fail_unless (get_boolean (msg, "valid"));
      assert_close (get_double (msg, "disparity"), DISPARITY, EDGE_TOLERANCE);
      /* Differenced against frame 10, not against frame 2. */
      assert_close (box_value (msg, "right-box", 0), rect_x (10),
          EDGE_TOLERANCE);
    }
    gst_structure_free (msg);
    gst_buffer_unref (out);
  }
  stereo_free (&st);
}

GST_END_TEST;

GST_START_TEST (test_property_changes_while_playing)
{
  Stereo st = stereo_new (FALSE);
  GstStructure *msg;
  GstBuffer *out;
  GstCaps *caps;
  GstVideoInfo info;
  gint i;

  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);
  for (i = 0; i < 3; i++) {
    push_pair (&st, i, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
    gst_buffer_unref (gst_harness_pull (st.left));
    msg = pop_reldisp_message (st.bus);
    fail_if (gst_structure_has_field (msg, "distance"));
    gst_structure_free (msg);
  }

  g_object_set (st.left->element, "baseline", 0.1, "hfov", 50.0, NULL);
  gst_util_set_object_arg (G_OBJECT (st.left->element), "output", "left");
  push_pair (&st, 3, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
  out = gst_harness_pull (st.left);
  msg = pop_reldisp_message (st.bus);
  fail_unless (gst_structure_has_field (msg, "distance"));
  fail_unless (get_boolean (msg, "valid"));
  assert_close (get_double (msg, "distance"),
      (WIDTH / 2.0) / tan (25.0 * G_PI / 180.0) * 0.1 /
      get_double (msg, "disparity"), 1e-9);
  caps = gst_pad_get_current_caps (st.left->sinkpad);
  fail_unless (gst_video_info_from_caps (&info, caps));
  fail_unless_equals_int (GST_VIDEO_INFO_WIDTH (&info), WIDTH);
  gst_caps_unref (caps);
  gst_structure_free (msg);
  gst_buffer_unref (out);

  g_object_set (st.left->element, "post-messages", FALSE, NULL);
  push_pair (&st, 4, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
  gst_buffer_unref (gst_harness_pull (st.left));
  fail_unless (pop_reldisp_message (st.bus) == NULL);
  stereo_free (&st);
}

GST_END_TEST;

GST_START_TEST (test_message_interval)
{
  Stereo st = stereo_new (FALSE);
  GstStructure *msg;
  guint frames_total = 0, messages = 0;
  gint i;

  g_object_set (st.left->element, "message-interval",
      (guint64) (100 * GST_MSECOND), NULL);
  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);
  for (i = 0; i < 12; i++) {
    push_pair (&st, i, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
    gst_buffer_unref (gst_harness_pull (st.left));
    while ((msg = pop_reldisp_message (st.bus))) {
      guint frames = 0, valid_frames = 0;

      fail_unless_equals_string (gst_structure_get_string (msg, "state"),
          "summary");
      fail_unless (gst_structure_get_uint (msg, "frames", &frames));
      fail_unless (gst_structure_get_uint (msg, "valid-frames",
              &valid_frames));
      /* 100 ms at 30 fps. */
      fail_unless (frames == 3 || frames == 4, "frames = %u", frames);
      fail_unless (valid_frames <= frames);
      fail_unless (valid_frames >= frames - 1);
      assert_close (get_double (msg, "disparity"), DISPARITY, EDGE_TOLERANCE);
      fail_unless (g_value_get_uint64 (gst_structure_get_value (msg,
                  "duration")) >= 100 * GST_MSECOND);
      frames_total += frames;
      messages++;
      gst_structure_free (msg);
    }
  }
  fail_unless (messages >= 3);
  fail_unless (frames_total <= 12);
  stereo_free (&st);
}

GST_END_TEST;

/* Live: when one camera stops delivering, the aggregator times out on the
 * clock and outputs with "stale" instead of waiting for ever. */
GST_START_TEST (test_live_with_test_clock)
{
  Stereo st = stereo_new (TRUE);
  GstStructure *msg;
  GstBuffer *out;
  GstQuery *query;
  gboolean live = FALSE;
  GstClockTime min_latency = 0, max_latency = 0;
  gint i;

  gst_harness_set_upstream_latency (st.left, FRAME_NS);
  gst_harness_set_upstream_latency (st.right, FRAME_NS);
  gst_harness_use_testclock (st.left);
  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);

  for (i = 0; i < 2; i++) {
    push_pair (&st, i, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
    out = gst_harness_pull (st.left);
    gst_buffer_unref (out);
  }
  while ((msg = pop_reldisp_message (st.bus)))
    gst_structure_free (msg);

  /* Only the left camera delivers frame 2. */
  fail_unless_equals_int (gst_harness_push (st.left, make_frame (0, 2,
              GST_VIDEO_FORMAT_GRAY8, WIDTH, HEIGHT, T (2),
              DUR (2, 1))), GST_FLOW_OK);
  fail_unless (gst_harness_crank_single_clock_wait (st.left));
  out = gst_harness_pull (st.left);
  fail_unless (out != NULL);
  fail_unless_equals_uint64 (GST_BUFFER_PTS (out), T (2));
  msg = pop_reldisp_message (st.bus);
  fail_unless (msg != NULL);
  fail_if (get_boolean (msg, "valid"));
  fail_unless_equals_string (gst_structure_get_string (msg, "state"),
      "stale");
  gst_structure_free (msg);
  gst_buffer_unref (out);

  query = gst_query_new_latency ();
  fail_unless (gst_pad_peer_query (st.left->sinkpad, query));
  gst_query_parse_latency (query, &live, &min_latency, &max_latency);
  fail_unless (live);
  /* Upstream's latency plus one output frame. */
  fail_unless (min_latency >= 2 * FRAME_NS - 1, "min latency %"
      GST_TIME_FORMAT, GST_TIME_ARGS (min_latency));
  gst_query_unref (query);
  stereo_free (&st);
}

GST_END_TEST;

/* The meta survives copies, videoconvert and videoscale; scaling rescales
 * the frame boxes and keeps the camera-pixel values. */
GST_START_TEST (test_meta_survives_transforms)
{
  Stereo st = stereo_new (FALSE);
  GstHarness *scale, *convert;
  GstBuffer *out = NULL, *copy, *scaled, *converted;
  GstRelDispMeta *meta, *m;
  gint i;

  stereo_set_caps (&st, "I420", "I420", WIDTH, HEIGHT, 30, 30);
  gst_harness_set_sink_caps_str (st.left, "video/x-raw,format=I420");
  for (i = 0; i < 3; i++) {
    if (out)
      gst_buffer_unref (out);
    push_pair (&st, i, GST_VIDEO_FORMAT_I420, GST_VIDEO_FORMAT_I420);
    out = gst_harness_pull (st.left);
  }
  meta = gst_buffer_get_reldisp_meta (out);
  fail_unless (meta && meta->valid);

  copy = gst_buffer_copy (out);
  m = gst_buffer_get_reldisp_meta (copy);
  fail_unless (m != NULL);
  assert_close (m->disparity, meta->disparity, 1e-12);
  gst_buffer_unref (copy);

  scale = gst_harness_new_parse ("videoscale");
  gst_harness_set_src_caps_str (scale, "video/x-raw,format=I420,width=320,"
      "height=120,framerate=30/1");
  gst_harness_set_sink_caps_str (scale, "video/x-raw,format=I420,width=160,"
      "height=60");
  scaled = gst_harness_push_and_pull (scale, gst_buffer_ref (out));
  fail_unless (scaled != NULL);
  m = gst_buffer_get_reldisp_meta (scaled);
  fail_unless (m != NULL, "videoscale dropped the meta");
  assert_close (m->disparity, meta->disparity, 1e-12);
  assert_close (m->right_box[0], meta->right_box[0], 1e-12);
  assert_close (m->right_frame_box[0], meta->right_frame_box[0] / 2, 1e-9);
  assert_close (m->right_frame_box[3], meta->right_frame_box[3] / 2, 1e-9);
  fail_unless (gst_buffer_get_custom_meta (scaled,
          GST_RELDISP_CUSTOM_META_NAME) != NULL);
  gst_buffer_unref (scaled);
  gst_harness_teardown (scale);

  convert = gst_harness_new_parse ("videoconvert");
  gst_harness_set_src_caps_str (convert, "video/x-raw,format=I420,width=320,"
      "height=120,framerate=30/1");
  gst_harness_set_sink_caps_str (convert, "video/x-raw,format=RGBx");
  converted = gst_harness_push_and_pull (convert, gst_buffer_ref (out));
  fail_unless (converted != NULL);
  m = gst_buffer_get_reldisp_meta (converted);
  fail_unless (m != NULL, "videoconvert dropped the meta");
  assert_close (m->disparity, meta->disparity, 1e-12);
  assert_close (m->right_frame_box[0], meta->right_frame_box[0], 1e-12);
  fail_unless (gst_buffer_get_custom_meta (converted,
          GST_RELDISP_CUSTOM_META_NAME) != NULL);
  gst_buffer_unref (converted);
  gst_harness_teardown (convert);

  gst_buffer_unref (out);
  stereo_free (&st);
}

GST_END_TEST;

/* Runs a pipeline until EOS or ERROR (bounded); returns the ERROR message
 * or NULL. */
static GstMessage *
run_pipeline (const gchar * description, GstClockTime timeout)
{
  GError *error = NULL;
  GstElement *pipeline = gst_parse_launch (description, &error);
  GstBus *bus;
  GstMessage *msg;
  GstMessage *result = NULL;

  fail_unless (pipeline != NULL, "%s", error ? error->message : "?");
  bus = gst_element_get_bus (pipeline);
  gst_element_set_state (pipeline, GST_STATE_PLAYING);
  msg = gst_bus_timed_pop_filtered (bus, timeout,
      GST_MESSAGE_EOS | GST_MESSAGE_ERROR);
  fail_unless (msg != NULL, "the pipeline neither ended nor failed: %s",
      description);
  if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR)
    result = gst_message_ref (msg);
  gst_message_unref (msg);
  gst_element_set_state (pipeline, GST_STATE_NULL);
  gst_object_unref (bus);
  gst_object_unref (pipeline);
  return result;
}

GST_START_TEST (test_size_mismatch_is_an_error)
{
  GstMessage *msg = run_pipeline ("videotestsrc num-buffers=30 ! "
      "video/x-raw,width=160,height=120 ! r.sink_left "
      "videotestsrc num-buffers=30 ! video/x-raw,width=176,height=144 ! "
      "r.sink_right reldisp name=r ! fakesink", 20 * GST_SECOND);
  GError *error = NULL;
  gchar *debug = NULL;

  fail_unless (msg != NULL, "no error for different sizes");
  gst_message_parse_error (msg, &error, &debug);
  fail_unless (g_error_matches (error, GST_CORE_ERROR,
          GST_CORE_ERROR_NEGOTIATION), "%s", error->message);
  fail_unless (strstr (error->message, "160x120") != NULL, "%s",
      error->message);
  fail_unless (strstr (error->message, "176x144") != NULL, "%s",
      error->message);
  fail_unless (strstr (error->message, "videoscale") != NULL);
  fail_unless (debug && strstr (debug, "sink_left") != NULL);
  g_error_free (error);
  g_free (debug);
  gst_message_unref (msg);
}

GST_END_TEST;

/* Runs a pipeline to EOS, counting the valid "reldisp" messages and those
 * whose disparity is within 0.25 px of the expected one. */
static void
count_valid_messages (const gchar * description, gdouble expected,
    gint * valid, gint * close_to_expected)
{
  GError *error = NULL;
  GstElement *pipeline = gst_parse_launch (description, &error);
  GstBus *bus;
  GstMessage *msg;
  gboolean done = FALSE;

  fail_unless (pipeline != NULL, "%s", error ? error->message : "?");
  *valid = *close_to_expected = 0;
  bus = gst_element_get_bus (pipeline);
  gst_element_set_state (pipeline, GST_STATE_PLAYING);
  while (!done && (msg = gst_bus_timed_pop_filtered (bus, 20 * GST_SECOND,
              GST_MESSAGE_EOS | GST_MESSAGE_ERROR | GST_MESSAGE_ELEMENT))) {
    const GstStructure *s = gst_message_get_structure (msg);

    if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR) {
      GError *err = NULL;

      gst_message_parse_error (msg, &err, NULL);
      fail ("error from %s: %s", description, err->message);
    }
    if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_EOS)
      done = TRUE;
    else if (s && gst_structure_has_name (s, "reldisp") &&
        get_boolean (s, "valid")) {
      (*valid)++;
      if (fabs (get_double (s, "disparity") - expected) <= 0.25)
        (*close_to_expected)++;
    }
    gst_message_unref (msg);
  }
  fail_unless (done, "no EOS from %s", description);
  gst_element_set_state (pipeline, GST_STATE_NULL);
  gst_object_unref (bus);
  gst_object_unref (pipeline);
}

#define TWO_VIEWS_OF_A_BALL(live) "videotestsrc pattern=ball num-buffers=40 " \
  "is-live=" live " ! video/x-raw,width=328,height=240 ! tee name=t " \
  "t. ! queue ! videocrop right=8 ! r.sink_left " \
  "t. ! queue ! videocrop left=8 ! r.sink_right "

GST_START_TEST (test_pipeline_from_the_docs)
{
  gint valid, close;

  count_valid_messages (TWO_VIEWS_OF_A_BALL ("false")
      "reldisp name=r ! videoconvert ! fakesink", 8.0, &valid, &close);
  /* The ball moves in every frame but the first. */
  fail_unless (valid >= 35, "%d valid", valid);
  fail_unless_equals_int (close, valid);
}

GST_END_TEST;

/* A live source (as v4l2src is), and an encoder downstream that picks the
 * output format. */
GST_START_TEST (test_live_source_and_jpegenc)
{
  gint valid, close;

  count_valid_messages (TWO_VIEWS_OF_A_BALL ("true")
      "reldisp name=r ! jpegenc ! fakesink sync=true", 8.0, &valid, &close);
  fail_unless (valid >= 30, "%d valid", valid);
  fail_unless_equals_int (close, valid);
}

GST_END_TEST;

static Suite *
reldisp_suite (void)
{
  Suite *s = suite_create ("reldisp");
  TCase *tc = tcase_create ("general");

  suite_add_tcase (s, tc);
  tcase_add_test (tc, test_measures_known_motion);
  tcase_add_test (tc, test_metric_distance);
  tcase_add_test (tc, test_every_input_format);
  tcase_add_test (tc, test_mixed_input_formats);
  tcase_add_test (tc, test_output_modes);
  tcase_add_test (tc, test_annotation_every_output_format);
  tcase_add_test (tc, test_repeated_buffers);
  tcase_add_test (tc, test_eos_one_then_both);
  tcase_add_test (tc, test_flush_resets);
  tcase_add_test (tc, test_property_changes_while_playing);
  tcase_add_test (tc, test_message_interval);
  tcase_add_test (tc, test_live_with_test_clock);
  tcase_add_test (tc, test_meta_survives_transforms);
  tcase_add_test (tc, test_size_mismatch_is_an_error);
  tcase_add_test (tc, test_pipeline_from_the_docs);
  tcase_add_test (tc, test_live_source_and_jpegenc);
  return s;
}

GST_CHECK_MAIN (reldisp);
