/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * Robustness of the reldisp element: size changes, bad properties, cameras
 * at different rates or dropping frames, a stalled live camera, unlinked
 * pads, state cycles and brightness changes.  Each test fails if the
 * behaviour regresses.
 */

#include "reldisp-helpers.h"

/* A rectangle moving at constant speed, rendered for time t (s): the scene
 * is a function of time, not of the frame number, so cameras at different
 * rates see the same motion. */
#define SPEED 20.0              /* px per second: stays in view for 3.5 s */

static GstBuffer *
frame_at (gint camera, GstClockTime pts, GstClockTime duration,
    gint width, gint height)
{
  gdouble t = (gdouble) pts / GST_SECOND;
  gdouble x = 40.0 + SPEED * t + (camera == 0 ? DISPARITY : 0.0);
  GstBuffer *buf = render_gray (width, height, x, x + 30, 30, 80);

  GST_BUFFER_PTS (buf) = pts;
  GST_BUFFER_DURATION (buf) = duration;
  return buf;
}

/* EOS on both pads; waits for the output's EOS and drops the buffers that
 * came before it (their messages stay on the bus). */
static void
end_both_and_drain (Stereo * st)
{
  GstBuffer *out;

  gst_harness_push_event (st->left, gst_event_new_eos ());
  gst_harness_push_event (st->right, gst_event_new_eos ());
  for (;;) {
    GstEvent *event = gst_harness_pull_event (st->left);
    gboolean eos = GST_EVENT_TYPE (event) == GST_EVENT_EOS;

    gst_event_unref (event);
    if (eos)
      break;
  }
  while ((out = gst_harness_try_pull (st->left)))
    gst_buffer_unref (out);
}

typedef struct
{
  gint valid;
  gint stale;
  gint outputs;
  gdouble worst_error;
} Counts;

static void
count_message (Counts * counts, const GstStructure * msg)
{
  const gchar *state = gst_structure_get_string (msg, "state");

  counts->outputs++;
  if (g_strcmp0 (state, "stale") == 0) {
    counts->stale++;
    fail_if (get_boolean (msg, "valid"), "a stale frame was measured");
  }
  if (get_boolean (msg, "valid")) {
    gdouble error = fabs (get_double (msg, "disparity") - DISPARITY);

    fail_unless_equals_string (state, "analysed");
    counts->valid++;
    counts->worst_error = MAX (counts->worst_error, error);
  }
}

/* Pushes two streams at their own rates, in timestamp order from one
 * thread, dropping the right camera's frames where drop[] says, then EOS;
 * counts the messages of every output frame. */
static Counts
run_rates (gint fps_left_n, gint fps_left_d, gint fps_right_n,
    gint fps_right_d, GstClockTime length, const gboolean * drop)
{
  Stereo st = stereo_new (FALSE);
  Counts counts = { 0, 0, 0, 0.0 };
  guint64 i = 0, j = 0;
  GstStructure *msg;
  GstBuffer *out;
  gchar *caps;

  caps = g_strdup_printf ("video/x-raw,format=GRAY8,width=%d,height=%d,"
      "framerate=%d/%d", WIDTH, HEIGHT, fps_left_n, fps_left_d);
  gst_harness_set_src_caps_str (st.left, caps);
  g_free (caps);
  caps = g_strdup_printf ("video/x-raw,format=GRAY8,width=%d,height=%d,"
      "framerate=%d/%d", WIDTH, HEIGHT, fps_right_n, fps_right_d);
  gst_harness_set_src_caps_str (st.right, caps);
  g_free (caps);

  for (;;) {
    GstClockTime tl = gst_util_uint64_scale (i, fps_left_d * GST_SECOND,
        fps_left_n);
    GstClockTime tr = gst_util_uint64_scale (j, fps_right_d * GST_SECOND,
        fps_right_n);

    if (tl >= length && tr >= length)
      break;
    /* The right camera first on a tie, so that the left frame that needs
     * it finds it queued. */
    if (tr <= tl && tr < length) {
      guint64 k = j + 1;
      GstClockTime next;

      /* A camera that drops a frame delivers the next one later; until
       * then its last frame stands (the aggregator repeats it). */
      while (drop && drop[k])
        k++;
      next = gst_util_uint64_scale (k, fps_right_d * GST_SECOND, fps_right_n);

      if (!drop || !drop[j])
        fail_unless_equals_int (gst_harness_push (st.right, frame_at (1, tr,
                    next - tr, WIDTH, HEIGHT)), GST_FLOW_OK);
      j++;
    } else {
      GstClockTime next = gst_util_uint64_scale (i + 1,
          fps_left_d * GST_SECOND, fps_left_n);

      fail_unless_equals_int (gst_harness_push (st.left, frame_at (0, tl,
                  next - tl, WIDTH, HEIGHT)), GST_FLOW_OK);
      i++;
    }
    while ((out = gst_harness_try_pull (st.left)))
      gst_buffer_unref (out);
    while ((msg = pop_reldisp_message (st.bus))) {
      count_message (&counts, msg);
      gst_structure_free (msg);
    }
  }
  end_both_and_drain (&st);
  while ((msg = pop_reldisp_message (st.bus))) {
    count_message (&counts, msg);
    gst_structure_free (msg);
  }
  stereo_free (&st);
  return counts;
}

/* The left-most and right-most points move SPEED px/s; when the cameras'
 * frames are up to a frame period apart, the disparity is off by what the
 * object moved in between. */
#define UNSYNCED_TOLERANCE (SPEED / 25.0 + EDGE_TOLERANCE)

GST_START_TEST (test_30_against_25_fps)
{
  Counts c = run_rates (30, 1, 25, 1, 3 * GST_SECOND, NULL);

  GST_INFO ("30/25 fps: %d outputs, %d valid, %d stale", c.outputs, c.valid,
      c.stale);
  fail_unless_equals_int (c.outputs, 90);
  /* 25 of every 30 output frames bring a new right frame. */
  fail_unless (c.valid >= 70 && c.valid <= 75, "%d valid", c.valid);
  fail_unless (c.stale >= 14 && c.stale <= 16, "%d stale", c.stale);
  fail_unless (c.worst_error <= UNSYNCED_TOLERANCE, "error %f",
      c.worst_error);
}

GST_END_TEST;

GST_START_TEST (test_30_against_29_97_fps)
{
  Counts c = run_rates (30, 1, 30000, 1001, 3 * GST_SECOND, NULL);

  /* The last right frame ends a little after 3 s: one more output. */
  fail_unless (c.outputs == 90 || c.outputs == 91, "%d outputs", c.outputs);
  /* 29.97 fps loses one frame in 1001 against 30: about none in 3 s. */
  fail_unless (c.valid >= 87, "%d valid", c.valid);
  fail_unless (c.worst_error <= UNSYNCED_TOLERANCE, "error %f",
      c.worst_error);
}

GST_END_TEST;

GST_START_TEST (test_randomly_dropped_frames)
{
  gboolean drop[91];
  GRand *rand = g_rand_new_with_seed (42);
  gint i, dropped = 0;
  Counts c;

  for (i = 0; i < 91; i++) {
    /* Never the first or the last frame, never two in a row. */
    drop[i] = i > 0 && i < 89 && !drop[i - 1] && g_rand_double (rand) < 0.15;
    dropped += drop[i];
  }
  g_rand_free (rand);
  c = run_rates (30, 1, 30, 1, 3 * GST_SECOND, drop);
  fail_unless_equals_int (c.outputs, 90);
  /* A dropped frame makes its output stale; the frame after it is measured
   * over two periods, in both cameras alike. */
  fail_unless (dropped >= 5);
  fail_unless_equals_int (c.stale, dropped);
  fail_unless_equals_int (c.valid, 90 - 1 - dropped);
  fail_unless (c.worst_error <= EDGE_TOLERANCE, "error %f", c.worst_error);
}

GST_END_TEST;

GST_START_TEST (test_size_change_mid_stream)
{
  Stereo st = stereo_new (FALSE);
  GstStructure *msg;
  GstVideoInfo info;
  GstCaps *caps;
  gint i;

  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);
  for (i = 0; i < 3; i++) {
    push_pair (&st, i, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
    gst_buffer_unref (gst_harness_pull (st.left));
    gst_structure_free (pop_reldisp_message (st.bus));
  }
  stereo_set_caps (&st, "GRAY8", "GRAY8", 176, 144, 30, 30);
  /* The aggregator renegotiates when the frames after the change arrive. */
  for (i = 3; i < 7; i++) {
    fail_unless_equals_int (gst_harness_push (st.left, make_frame (0, i,
                GST_VIDEO_FORMAT_GRAY8, 176, 144, T (i), DUR (i, 1))),
        GST_FLOW_OK);
    fail_unless_equals_int (gst_harness_push (st.right, make_frame (1, i,
                GST_VIDEO_FORMAT_GRAY8, 176, 144, T (i), DUR (i, 1))),
        GST_FLOW_OK);
  }
  end_both_and_drain (&st);
  caps = gst_pad_get_current_caps (st.left->sinkpad);
  fail_unless (gst_video_info_from_caps (&info, caps));
  fail_unless_equals_int (GST_VIDEO_INFO_WIDTH (&info), 2 * 176);
  fail_unless_equals_int (GST_VIDEO_INFO_HEIGHT (&info), 144);
  gst_caps_unref (caps);
  {
    gint after = 0, valid = 0;

    while ((msg = pop_reldisp_message (st.bus))) {
      const gchar *state = gst_structure_get_string (msg, "state");

      /* No difference is ever taken across sizes: the first frame at the
       * new size is the new reference. */
      if (after == 0) {
        fail_unless_equals_string (state, "reset-size");
      } else if (get_boolean (msg, "valid")) {
        assert_close (get_double (msg, "disparity"), DISPARITY,
            EDGE_TOLERANCE);
        valid++;
      }
      after++;
      gst_structure_free (msg);
    }
    fail_unless (after >= 3, "%d frames after the change", after);
    fail_unless (valid >= 2, "%d valid after the change", valid);
  }
  stereo_free (&st);
}

GST_END_TEST;

GST_START_TEST (test_out_of_range_properties)
{
  Stereo st = stereo_new (FALSE);
  gdouble hfov = 0, baseline = 0, sigma = 0;
  gint i;

  g_object_set (st.left->element, "hfov", 60.0, "baseline", 0.08, NULL);
  ASSERT_WARNING (g_object_set (st.left->element, "hfov", 180.0, NULL));
  ASSERT_WARNING (g_object_set (st.left->element, "hfov", 250.0, NULL));
  ASSERT_WARNING (g_object_set (st.left->element, "baseline", -0.5, NULL));
  ASSERT_WARNING (g_object_set (st.left->element, "blur-sigma", 50.0, NULL));
  ASSERT_WARNING (g_object_set (st.left->element, "threshold", 300, NULL));
  g_object_get (st.left->element, "hfov", &hfov, "baseline", &baseline,
      "blur-sigma", &sigma, NULL);
  assert_close (hfov, 60.0, 0.0);
  assert_close (baseline, 0.08, 0.0);
  assert_close (sigma, 1.0, 0.0);

  /* The element keeps running with the values it had. */
  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);
  for (i = 0; i < 3; i++) {
    GstStructure *msg;

    push_pair (&st, i, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
    gst_buffer_unref (gst_harness_pull (st.left));
    msg = pop_reldisp_message (st.bus);
    if (i > 0) {
      fail_unless (get_boolean (msg, "valid"));
      fail_unless (isfinite (get_double (msg, "distance")));
    }
    gst_structure_free (msg);
  }
  stereo_free (&st);
}

GST_END_TEST;

/* A live camera stalls for 2 s: the pipeline goes on (the aggregator times
 * out on the clock), nothing is measured meanwhile, and measuring resumes
 * once the camera is back. */
GST_START_TEST (test_live_camera_stalls)
{
  Stereo st = stereo_new (TRUE);
  GstStructure *msg;
  GstBuffer *out;
  gint i, stalled_outputs = 0, resumed_valid = 0;
  gboolean seen_reset = FALSE;

  gst_harness_set_upstream_latency (st.left, FRAME_NS);
  gst_harness_set_upstream_latency (st.right, FRAME_NS);
  gst_harness_use_testclock (st.left);
  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);

  for (i = 0; i < 100; i++) {
    gboolean right_delivers = i < 5 || i >= 65;

    fail_unless_equals_int (gst_harness_push (st.left, frame_at (0, T (i),
                DUR (i, 1), WIDTH, HEIGHT)), GST_FLOW_OK);
    if (right_delivers) {
      fail_unless_equals_int (gst_harness_push (st.right, frame_at (1, T (i),
                  DUR (i, 1), WIDTH, HEIGHT)), GST_FLOW_OK);
    } else {
      fail_unless (gst_harness_crank_single_clock_wait (st.left));
    }
    out = gst_harness_pull (st.left);
    fail_unless (out != NULL);
    fail_unless_equals_uint64 (GST_BUFFER_PTS (out), T (i));
    gst_buffer_unref (out);
    while ((msg = pop_reldisp_message (st.bus))) {
      const gchar *state = gst_structure_get_string (msg, "state");

      if (!right_delivers) {
        fail_if (get_boolean (msg, "valid"), "measured during the stall");
        stalled_outputs++;
      } else if (i >= 65) {
        if (g_strcmp0 (state, "reset-time") == 0)
          seen_reset = TRUE;
        if (get_boolean (msg, "valid")) {
          assert_close (get_double (msg, "disparity"), DISPARITY,
              EDGE_TOLERANCE);
          resumed_valid++;
        }
      }
      gst_structure_free (msg);
    }
  }
  fail_unless_equals_int (stalled_outputs, 60);
  /* The first frame back is 2 s after the last one measured: too far to
   * difference, it becomes the reference. */
  fail_unless (seen_reset);
  fail_unless (resumed_valid >= 33, "%d valid after the stall",
      resumed_valid);
  stereo_free (&st);
}

GST_END_TEST;

static GstMessage *
wait_for_end (GstElement * pipeline, GstClockTime timeout)
{
  GstBus *bus = gst_element_get_bus (pipeline);
  GstMessage *msg = gst_bus_timed_pop_filtered (bus, timeout,
      GST_MESSAGE_EOS | GST_MESSAGE_ERROR);

  gst_object_unref (bus);
  return msg;
}

GST_START_TEST (test_unlinked_pad_is_an_error)
{
  GstElement *pipeline = gst_parse_launch ("videotestsrc num-buffers=30 ! "
      "r.sink_left reldisp name=r ! fakesink", NULL);
  GstMessage *msg;
  GError *error = NULL;

  gst_element_set_state (pipeline, GST_STATE_PLAYING);
  msg = wait_for_end (pipeline, 10 * GST_SECOND);
  fail_unless (msg != NULL, "hung with an unlinked pad");
  fail_unless_equals_int (GST_MESSAGE_TYPE (msg), GST_MESSAGE_ERROR);
  gst_message_parse_error (msg, &error, NULL);
  fail_unless (strstr (error->message, "sink_right") != NULL, "%s",
      error->message);
  g_error_free (error);
  gst_message_unref (msg);
  gst_element_set_state (pipeline, GST_STATE_NULL);
  gst_object_unref (pipeline);
}

GST_END_TEST;

/* An application removes the right camera while playing: the left one goes
 * on to its end. */
GST_START_TEST (test_camera_removed_while_playing)
{
  GstElement *pipeline = gst_parse_launch ("videotestsrc is-live=true "
      "num-buffers=60 ! video/x-raw,width=160,height=120 ! r.sink_left "
      "videotestsrc name=right is-live=true ! video/x-raw,width=160,height=120 "
      "! r.sink_right reldisp name=r ! fakesink", NULL);
  GstElement *right = gst_bin_get_by_name (GST_BIN (pipeline), "right");
  GstElement *reldisp = gst_bin_get_by_name (GST_BIN (pipeline), "r");
  GstPad *sink = gst_element_get_static_pad (reldisp, "sink_right");
  GstPad *peer;
  GstMessage *msg;

  gst_element_set_state (pipeline, GST_STATE_PLAYING);
  g_usleep (300 * G_USEC_PER_SEC / 1000);
  gst_element_set_locked_state (right, TRUE);
  gst_element_set_state (right, GST_STATE_NULL);
  peer = gst_pad_get_peer (sink);
  /* The caps filter between them goes with it. */
  fail_unless (gst_pad_unlink (peer, sink));
  gst_object_unref (peer);

  msg = wait_for_end (pipeline, 10 * GST_SECOND);
  fail_unless (msg != NULL, "hung after the right camera was removed");
  fail_unless_equals_int (GST_MESSAGE_TYPE (msg), GST_MESSAGE_EOS);
  gst_message_unref (msg);
  gst_element_set_state (pipeline, GST_STATE_NULL);
  gst_object_unref (sink);
  gst_object_unref (reldisp);
  gst_object_unref (right);
  gst_object_unref (pipeline);
}

GST_END_TEST;

GST_START_TEST (test_state_cycles)
{
  GstElement *pipeline = gst_parse_launch ("videotestsrc pattern=ball ! "
      "video/x-raw,width=96,height=64 ! tee name=t t. ! queue ! r.sink_left "
      "t. ! queue ! r.sink_right reldisp name=r ! fakesink", NULL);
  GstBus *bus = gst_element_get_bus (pipeline);
  gint i;

  for (i = 0; i < 200; i++) {
    GstMessage *msg;

    fail_unless (gst_element_set_state (pipeline, GST_STATE_PLAYING) !=
        GST_STATE_CHANGE_FAILURE);
    /* Until a frame has gone through. */
    msg = gst_bus_timed_pop_filtered (bus, 10 * GST_SECOND,
        GST_MESSAGE_ELEMENT | GST_MESSAGE_ERROR);
    fail_unless (msg != NULL, "cycle %d hung", i);
    fail_if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR);
    gst_message_unref (msg);
    fail_unless_equals_int (gst_element_set_state (pipeline, GST_STATE_NULL),
        GST_STATE_CHANGE_SUCCESS);
    gst_bus_set_flushing (bus, TRUE);
    gst_bus_set_flushing (bus, FALSE);
  }
  gst_object_unref (bus);
  gst_object_unref (pipeline);
}

GST_END_TEST;

/* Auto-exposure: a global brightness step between two frames of a static
 * textured scene makes every pixel move.  The frame is flagged and nothing
 * is measured; the next one is measured again. */
GST_START_TEST (test_brightness_step)
{
  Stereo st = stereo_new (FALSE);
  gint i;

  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);
  for (i = 0; i < 6; i++) {
    gdouble gain = i == 3 ? 1.15 : 1.0;
    GstBuffer *frames[2];
    GstStructure *msg;
    GstBuffer *out;
    gint c;

    for (c = 0; c < 2; c++) {
      GstMapInfo map;
      gsize k;

      frames[c] = make_frame (c, i, GST_VIDEO_FORMAT_GRAY8, WIDTH, HEIGHT,
          T (i), DUR (i, 1));
      gst_buffer_map (frames[c], &map, GST_MAP_READWRITE);
      for (k = 0; k < map.size; k++)
        map.data[k] = (guint8) MIN (255, lround (map.data[k] * gain));
      gst_buffer_unmap (frames[c], &map);
    }
    fail_unless_equals_int (gst_harness_push (st.left, frames[0]),
        GST_FLOW_OK);
    fail_unless_equals_int (gst_harness_push (st.right, frames[1]),
        GST_FLOW_OK);
    out = gst_harness_pull (st.left);
    msg = pop_reldisp_message (st.bus);
    fail_unless (msg != NULL);
    if (i == 3 || i == 4) {
      /* Up at 3, back down at 4. */
      fail_unless (get_boolean (msg, "brightness-change"));
      fail_if (get_boolean (msg, "valid"));
      assert_close (get_double (msg, "left-brightness-gain"),
          i == 3 ? 1.15 : 1 / 1.15, 0.02);
      fail_unless (gst_buffer_get_reldisp_meta (out)->brightness_change);
    } else if (i > 0) {
      fail_if (get_boolean (msg, "brightness-change"));
      fail_unless (get_boolean (msg, "valid"));
      assert_close (get_double (msg, "disparity"), DISPARITY, EDGE_TOLERANCE);
    }
    gst_structure_free (msg);
    gst_buffer_unref (out);
  }
  stereo_free (&st);
}

GST_END_TEST;

static Suite *
reldisp_robustness_suite (void)
{
  Suite *s = suite_create ("reldisp-robustness");
  TCase *tc = tcase_create ("general");

  suite_add_tcase (s, tc);
  tcase_add_test (tc, test_30_against_25_fps);
  tcase_add_test (tc, test_30_against_29_97_fps);
  tcase_add_test (tc, test_randomly_dropped_frames);
  tcase_add_test (tc, test_size_change_mid_stream);
  tcase_add_test (tc, test_out_of_range_properties);
  tcase_add_test (tc, test_live_camera_stalls);
  tcase_add_test (tc, test_unlinked_pad_is_an_error);
  tcase_add_test (tc, test_camera_removed_while_playing);
  tcase_add_test (tc, test_state_cycles);
  tcase_add_test (tc, test_brightness_step);
  return s;
}

GST_CHECK_MAIN (reldisp_robustness);
