/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * reldisp in whole pipelines as users build them: live sources into a
 * synchronised sink, a slower display after reldisp, inputs with alpha into
 * an output without, and the plugins the tests themselves load.
 */

#include "reldisp-helpers.h"

#define FPS 30

typedef struct
{
  guint messages;
  guint analysed;
  guint valid;
  guint warnings;
  gchar *first_warning;
} Seen;

static void
seen_clear (Seen * seen)
{
  g_free (seen->first_warning);
}

static void
count_message (const GstStructure * s, gpointer data)
{
  Seen *seen = data;
  gboolean valid = FALSE;

  if (!gst_structure_has_name (s, "reldisp"))
    return;
  seen->messages++;
  seen->analysed += g_str_equal (gst_structure_get_string (s, "state"),
      "analysed");
  gst_structure_get_boolean (s, "valid", &valid);
  seen->valid += valid;
}

static void
count_warning (const gchar * text, gpointer data)
{
  Seen *seen = data;

  if (!seen->first_warning)
    seen->first_warning = g_strdup (text);
  seen->warnings++;
}

/* Runs a pipeline to EOS, counting reldisp messages and warnings. */
static void
run_to_eos (GstElement * pipeline, Seen * seen)
{
  memset (seen, 0, sizeof (*seen));
  run_pipeline_to_eos (pipeline, count_message, count_warning, seen);
}

static GstElement *
launch (const gchar * description)
{
  GError *err = NULL;
  GstElement *pipeline = gst_parse_launch (description, &err);

  fail_unless (pipeline != NULL, "%s: %s", description,
      err ? err->message : "?");
  g_clear_error (&err);
  return pipeline;
}

/* Waits for a latency message from element: a live source posts one when
 * its caps set its latency, which a query before them could not give. */
static gboolean
wait_for_latency_message (GstElement * pipeline, GstElement * element)
{
  GstBus *bus = gst_element_get_bus (pipeline);
  gint64 deadline = g_get_monotonic_time () + 10 * G_TIME_SPAN_SECOND;
  gboolean seen = FALSE;

  while (!seen && g_get_monotonic_time () < deadline) {
    GstMessage *msg = gst_bus_timed_pop_filtered (bus, 100 * GST_MSECOND,
        GST_MESSAGE_LATENCY);

    if (msg) {
      seen = GST_MESSAGE_SRC (msg) == GST_OBJECT (element);
      gst_message_unref (msg);
    }
  }
  gst_object_unref (bus);
  return seen;
}

/* The live pipeline of the docs: two live test cameras into reldisp into a
 * synchronised sink.  The sources report a frame of latency once their caps
 * are set (and say so on the bus), the pipeline raises no warning (no "add
 * queues", no processing deadline), and the pairs are analysed. */
GST_START_TEST (test_live_pipeline_runs_clean)
{
  const guint frames = 90;
  /* 320x240: the test sources render in real time even beside the other
   * tests under the sanitizers (a camera costs no CPU). */
  GstElement *pipeline = launch ("reldisptestsrc name=left view=left "
      "is-live=true num-buffers=90 ! video/x-raw,width=320,height=240 ! "
      "r.sink_left reldisptestsrc view=right is-live=true num-buffers=90 ! "
      "video/x-raw,width=320,height=240 ! r.sink_right "
      "reldisp name=r baseline=0.08 hfov=60 ! fakesink sync=true");
  GstElement *left = gst_bin_get_by_name (GST_BIN (pipeline), "left");
  GstQuery *query = gst_query_new_latency ();
  GstClockTime min = 0, max = 0;
  gboolean live = FALSE;
  Seen seen;

  fail_unless (gst_element_set_state (pipeline, GST_STATE_PAUSED) !=
      GST_STATE_CHANGE_FAILURE);
  fail_unless (gst_element_get_state (pipeline, NULL, NULL,
          10 * GST_SECOND) != GST_STATE_CHANGE_FAILURE);
  fail_unless (wait_for_latency_message (pipeline, left),
      "no latency message from the left source");
  fail_unless (gst_element_query (left, query));
  gst_query_parse_latency (query, &live, &min, &max);
  fail_unless (live);
  fail_unless_equals_uint64 (min, GST_SECOND / FPS);
  fail_unless (!GST_CLOCK_TIME_IS_VALID (max) || max >= min);
  gst_query_unref (query);
  gst_object_unref (left);

  run_to_eos (pipeline, &seen);
  fail_unless (seen.warnings == 0, "%u warnings, the first: %s",
      seen.warnings, seen.first_warning);
  /* The first pair is the reference; on a busy test machine a pair may go
   * stale when one camera's frame is late. */
  fail_unless (seen.analysed * 100 >= (frames - 1) * 90,
      "%u of %u pairs analysed", seen.analysed, frames - 1);
  fail_unless (seen.valid > 0);
  seen_clear (&seen);
  gst_object_unref (pipeline);
}

GST_END_TEST;

/* A user thins the display: reldisp ! videorate ! 5 fps.  The analysis
 * still runs at the cameras' rate, every pair with its message. */
GST_START_TEST (test_slower_display_analyses_every_pair)
{
  GstElement *pipeline = launch ("reldisptestsrc view=left num-buffers=60 ! "
      "r.sink_left reldisptestsrc view=right num-buffers=60 ! r.sink_right "
      "reldisp name=r ! videorate ! video/x-raw,framerate=5/1 ! fakesink");
  Seen seen;

  run_to_eos (pipeline, &seen);
  fail_unless_equals_int (seen.analysed, 59);
  fail_unless (seen.valid >= 50, "%u valid", seen.valid);
  seen_clear (&seen);
  gst_object_unref (pipeline);

  /* At 1 fps too: no gap between analysed pairs resets the state. */
  pipeline = launch ("reldisptestsrc view=left num-buffers=60 ! r.sink_left "
      "reldisptestsrc view=right num-buffers=60 ! r.sink_right "
      "reldisp name=r ! videorate ! video/x-raw,framerate=1/1 ! fakesink");
  run_to_eos (pipeline, &seen);
  fail_unless_equals_int (seen.analysed, 59);
  seen_clear (&seen);
  gst_object_unref (pipeline);
}

GST_END_TEST;

/* Cameras with alpha (BGRA, RGBA) into an output without: reldisp blends
 * nothing, so any output format is fine. */
GST_START_TEST (test_alpha_input_any_output)
{
  static const gchar *cases[][2] = {
    {"BGRA", "I420"}, {"RGBA", "NV12"}, {"ARGB", "GRAY8"}, {"I420", "BGRA"},
  };
  guint i;

  for (i = 0; i < G_N_ELEMENTS (cases); i++) {
    gchar *description = g_strdup_printf ("reldisptestsrc view=left "
        "num-buffers=20 ! video/x-raw,format=%s,width=320,height=240 ! "
        "r.sink_left reldisptestsrc view=right num-buffers=20 ! "
        "video/x-raw,format=%s,width=320,height=240 ! r.sink_right "
        "reldisp name=r ! video/x-raw,format=%s ! fakesink", cases[i][0],
        cases[i][0], cases[i][1]);
    GstElement *pipeline = launch (description);
    Seen seen;

    run_to_eos (pipeline, &seen);
    fail_unless_equals_int (seen.analysed, 19);
    fail_unless (seen.valid > 10, "%s into %s: %u valid", cases[i][0],
        cases[i][1], seen.valid);
    seen_clear (&seen);
    gst_object_unref (pipeline);
    g_free (description);
  }
}

GST_END_TEST;

typedef struct
{
  guint analysed;
  guint valid;
  guint off_5px;
  GArray *errors;
  gint64 skew;
} Skewed;

/* The sideways walker stays at 2 m: 320 px across 60 degrees, cameras 8 cm
 * apart, a disparity of (160 / tan 30 deg) * 0.08 / 2 = 11.085 px. */
#define SIDEWAYS_DISPARITY 11.085

static void
measure_skewed (const GstStructure * s, gpointer data)
{
  Skewed *k = data;
  gboolean valid = FALSE;
  gdouble disparity = 0.0, error;

  if (!gst_structure_has_name (s, "reldisp") ||
      !g_str_equal (gst_structure_get_string (s, "state"), "analysed"))
    return;
  k->analysed++;
  gst_structure_get_int64 (s, "camera-skew", &k->skew);
  gst_structure_get_boolean (s, "valid", &valid);
  if (!valid)
    return;
  gst_structure_get_double (s, "disparity", &disparity);
  error = fabs (disparity - SIDEWAYS_DISPARITY);
  k->valid++;
  k->off_5px += error > 5.0;
  g_array_append_val (k->errors, error);
}

static gint
compare_doubles (gconstpointer a, gconstpointer b)
{
  gdouble x = *(const gdouble *) a, y = *(const gdouble *) b;

  return x < y ? -1 : x > y;
}

/* Runs a sideways walker's pipeline to EOS: at least 90 % of the pairs
 * analysed are valid (only the walker's turns are refused), their median
 * error is at most max_median px and none is off by 5 px. */
static void
check_sideways_walker (const gchar * description, gdouble max_median,
    Skewed * k)
{
  GstElement *pipeline = launch (description);
  gdouble median;

  k->errors = g_array_new (FALSE, FALSE, sizeof (gdouble));
  run_pipeline_to_eos (pipeline, measure_skewed, NULL, k);
  fail_unless (k->valid * 10 >= k->analysed * 9, "%u of %u valid", k->valid,
      k->analysed);
  fail_unless (k->errors->len > 0);
  g_array_sort (k->errors, compare_doubles);
  median = g_array_index (k->errors, gdouble, k->errors->len / 2);
  fail_unless (median <= max_median, "median error %f px", median);
  fail_unless_equals_int (k->off_5px, 0);
  g_array_free (k->errors, TRUE);
  gst_object_unref (pipeline);
}

/* Free-running cameras: the right one exposes 16.7 ms after the left, and
 * its buffers say so (as v4l2src's do).  A walker crossing at 2 m would
 * read about 1.8 px too near or too far without the compensation. */
GST_START_TEST (test_free_running_cameras)
{
  Skewed k = { 0 };

  check_sideways_walker ("reldisptestsrc view=left scenario=sideways "
      "num-buffers=240 ! video/x-raw,width=320,height=240 ! r.sink_left "
      "reldisptestsrc view=right scenario=sideways time-offset=16666667 "
      "num-buffers=240 ! video/x-raw,width=320,height=240 ! r.sink_right "
      "reldisp name=r ! fakesink", 0.5, &k);
  fail_unless (llabs (k.skew - 16666667) <= 1000, "camera-skew %"
      G_GINT64_FORMAT, k.skew);
}

GST_END_TEST;

/* A 30 fps camera beside a 25 fps one: the aggregator pairs each of the
 * slower camera's frames with the faster one's current frame, and every
 * such pair is measured as well as with equal rates. */
GST_START_TEST (test_cameras_at_different_rates)
{
  Skewed k = { 0 };

  check_sideways_walker ("reldisptestsrc view=left scenario=sideways "
      "num-buffers=240 ! video/x-raw,width=320,height=240,framerate=30/1 ! "
      "r.sink_left "
      "reldisptestsrc view=right scenario=sideways num-buffers=200 ! "
      "video/x-raw,width=320,height=240,framerate=25/1 ! r.sink_right "
      "reldisp name=r ! fakesink", 0.25, &k);
  fail_unless (k.analysed >= 180, "only %u pairs analysed", k.analysed);
}

GST_END_TEST;

/* The tests load only the plugins they use, whatever else is installed
 * (other plugins' own leaks and crashes are not this project's). */
GST_START_TEST (test_only_the_plugins_the_tests_use)
{
  const gchar *list = g_getenv ("RELDISP_TEST_PLUGINS");
  GList *plugins = gst_registry_get_plugin_list (gst_registry_get ());
  gchar **allowed;
  GstPlugin *own;
  GList *l;
  guint found = 0;

  fail_unless (list != NULL, "RELDISP_TEST_PLUGINS is not set");
  allowed = g_strsplit (list, ":", -1);
  for (l = plugins; l; l = l->next) {
    const gchar *name = gst_plugin_get_name (l->data);

    /* staticelements: GStreamer's own, built into libgstreamer. */
    fail_unless (g_str_equal (name, "staticelements") ||
        g_strv_contains ((const gchar * const *) allowed, name),
        "plugin %s (%s) was loaded", name, gst_plugin_get_filename (l->data));
    found++;
  }
  /* The test's own elements were found. */
  fail_unless (found >= 2);
  own = gst_registry_find_plugin (gst_registry_get (), "reldisp");
  fail_unless (own != NULL);
  gst_object_unref (own);
  gst_plugin_list_free (plugins);
  g_strfreev (allowed);
}

GST_END_TEST;

static Suite *
reldisp_pipelines_suite (void)
{
  Suite *s = suite_create ("reldisp-pipelines");
  TCase *tc = tcase_create ("general");

  suite_add_tcase (s, tc);
  tcase_add_test (tc, test_live_pipeline_runs_clean);
  tcase_add_test (tc, test_slower_display_analyses_every_pair);
  tcase_add_test (tc, test_alpha_input_any_output);
  tcase_add_test (tc, test_free_running_cameras);
  tcase_add_test (tc, test_cameras_at_different_rates);
  tcase_add_test (tc, test_only_the_plugins_the_tests_use);
  return s;
}

GST_CHECK_MAIN (reldisp_pipelines);
