/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * Element benchmark: the cost per output frame of reldisp (side by side,
 * annotated), of compositor making the same side-by-side picture from the
 * same two streams, of reldisp output=left, and of the opencv plugin's
 * disparity element where it is installed.  Every pipeline is fed from two
 * appsrc with the same pre-rendered I420 frames into fakesink; the
 * pipelines are interleaved in each repetition.  Then the resident memory
 * of a long reldisp run, sampled along the way.
 *
 *   bench-element [--frames N] [--reps N] [--soak-frames N]
 */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gst/gst.h>
#include <gst/app/gstappsrc.h>

#define N_RENDERED 16

static gint WIDTH = 640;
static gint HEIGHT = 480;
/* Soak check: the largest growth of resident memory allowed after warm-up
 * (the second sample); 0 = report only. */
static glong max_growth_kib = 0;
static glong rss_after_warm_up = -1;
static glong rss_peak = -1;

typedef struct
{
  GstBuffer *frames[2][N_RENDERED];
  GstCaps *caps;
} Footage;

typedef struct
{
  GstBuffer **frames;
  guint64 pushed;
  guint64 total;
} Feeder;

static void
render_footage (Footage * footage, const gchar * format)
{
  gint view;

  for (view = 0; view < 2; view++) {
    gchar *desc = g_strdup_printf ("reldisptestsrc view=%s num-buffers=%d ! "
        "video/x-raw,format=%s,width=%d,height=%d,framerate=30/1 ! "
        "appsink name=sink sync=false", view == 0 ? "left" : "right",
        N_RENDERED, format, WIDTH, HEIGHT);
    GstElement *pipeline = gst_parse_launch (desc, NULL);
    GstElement *sink = gst_bin_get_by_name (GST_BIN (pipeline), "sink");
    gint i;

    gst_element_set_state (pipeline, GST_STATE_PLAYING);
    for (i = 0; i < N_RENDERED; i++) {
      GstSample *sample = NULL;

      g_signal_emit_by_name (sink, "pull-sample", &sample);
      g_assert (sample);
      footage->frames[view][i] = gst_buffer_ref (gst_sample_get_buffer
          (sample));
      if (!footage->caps)
        footage->caps = gst_caps_ref (gst_sample_get_caps (sample));
      gst_sample_unref (sample);
    }
    gst_element_set_state (pipeline, GST_STATE_NULL);
    gst_object_unref (sink);
    gst_object_unref (pipeline);
    g_free (desc);
  }
}

static void
need_data (GstAppSrc * src, G_GNUC_UNUSED guint length, gpointer user_data)
{
  Feeder *f = user_data;
  GstBuffer *buf;

  if (f->pushed >= f->total) {
    gst_app_src_end_of_stream (src);
    return;
  }
  /* A new buffer sharing the rendered frame's memory. */
  buf = gst_buffer_copy (f->frames[f->pushed % N_RENDERED]);
  GST_BUFFER_PTS (buf) = gst_util_uint64_scale (f->pushed, GST_SECOND, 30);
  GST_BUFFER_DURATION (buf) = gst_util_uint64_scale (f->pushed + 1,
      GST_SECOND, 30) - GST_BUFFER_PTS (buf);
  f->pushed++;
  gst_app_src_push_buffer (src, buf);
}

static glong
rss_kib (void)
{
  FILE *f = fopen ("/proc/self/status", "r");
  gchar line[256];
  glong kib = -1;

  if (!f)
    return -1;
  while (fgets (line, sizeof (line), f))
    if (sscanf (line, "VmRSS: %ld kB", &kib) == 1)
      break;
  fclose (f);
  return kib;
}

/* Runs the pipeline over frames; returns ms per output frame. */
static gdouble
run (const gchar * description, Footage * footage, guint64 frames,
    guint64 rss_every)
{
  GError *error = NULL;
  GstElement *pipeline = gst_parse_launch (description, &error);
  Feeder feeders[2];
  GstBus *bus;
  GstMessage *msg;
  gint64 start, end;
  gint view;

  if (!pipeline) {
    g_printerr ("cannot build %s: %s\n", description, error->message);
    exit (1);
  }
  for (view = 0; view < 2; view++) {
    gchar name[8];
    GstElement *src;
    GstAppSrcCallbacks callbacks;

    memset (&callbacks, 0, sizeof (callbacks));
    callbacks.need_data = need_data;
    g_snprintf (name, sizeof (name), "src%d", view);
    src = gst_bin_get_by_name (GST_BIN (pipeline), name);
    feeders[view].frames = footage->frames[view];
    feeders[view].pushed = 0;
    feeders[view].total = frames;
    g_object_set (src, "caps", footage->caps, "format", GST_FORMAT_TIME,
        "max-buffers", (guint64) 4, NULL);
    gst_app_src_set_callbacks (GST_APP_SRC (src), &callbacks, &feeders[view],
        NULL);
    gst_object_unref (src);
  }
  bus = gst_element_get_bus (pipeline);
  gst_element_set_state (pipeline, GST_STATE_PAUSED);
  gst_element_get_state (pipeline, NULL, NULL, GST_CLOCK_TIME_NONE);
  start = g_get_monotonic_time ();
  gst_element_set_state (pipeline, GST_STATE_PLAYING);
  if (rss_every) {
    guint64 next = 0;

    while (!(msg = gst_bus_timed_pop_filtered (bus, 200 * GST_MSECOND,
                GST_MESSAGE_EOS | GST_MESSAGE_ERROR))) {
      if (feeders[0].pushed >= next) {
        glong rss = rss_kib ();

        g_print ("| %" G_GUINT64_FORMAT " | %ld |\n", feeders[0].pushed, rss);
        if (next == rss_every)
          rss_after_warm_up = rss;
        if (next >= rss_every)
          rss_peak = MAX (rss_peak, rss);
        next += rss_every;
      }
    }
  } else {
    msg = gst_bus_timed_pop_filtered (bus, GST_CLOCK_TIME_NONE,
        GST_MESSAGE_EOS | GST_MESSAGE_ERROR);
  }
  end = g_get_monotonic_time ();
  if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR) {
    GError *err = NULL;

    gst_message_parse_error (msg, &err, NULL);
    g_printerr ("%s: %s\n", description, err->message);
    exit (1);
  }
  gst_message_unref (msg);
  if (rss_every) {
    glong rss = rss_kib ();

    g_print ("| %" G_GUINT64_FORMAT " (end) | %ld |\n", frames, rss);
    rss_peak = MAX (rss_peak, rss);
  }
  gst_element_set_state (pipeline, GST_STATE_NULL);
  gst_object_unref (bus);
  gst_object_unref (pipeline);
  return (end - start) / 1000.0 / frames;
}

static int
compare (const void *a, const void *b)
{
  gdouble x = *(const gdouble *) a, y = *(const gdouble *) b;
  return x < y ? -1 : x > y;
}

int
main (int argc, char **argv)
{
  guint64 frames = 600, soak = 100000;
  gint reps = 5, i, p, n_pipelines;
  gboolean soak_only;
  Footage i420 = { {{0}}, NULL }, rgb = { {{0}}, NULL };
  const gchar *names[4];
  gchar *descriptions[4];
  Footage *inputs[4];
  gdouble times[4][32];

  for (i = 1; i + 1 < argc; i += 2) {
    if (!strcmp (argv[i], "--frames"))
      frames = g_ascii_strtoull (argv[i + 1], NULL, 10);
    else if (!strcmp (argv[i], "--reps"))
      reps = CLAMP (atoi (argv[i + 1]), 1, 32);
    else if (!strcmp (argv[i], "--soak-frames"))
      soak = g_ascii_strtoull (argv[i + 1], NULL, 10);
    else if (!strcmp (argv[i], "--size"))
      sscanf (argv[i + 1], "%dx%d", &WIDTH, &HEIGHT);
    else if (!strcmp (argv[i], "--max-growth-kib"))
      max_growth_kib = atol (argv[i + 1]);
  }
  soak_only = max_growth_kib > 0;
  gst_init (&argc, &argv);
  render_footage (&i420, "I420");

  n_pipelines = 0;
  names[n_pipelines] = "reldisp side-by-side, annotated";
  inputs[n_pipelines] = &i420;
  descriptions[n_pipelines++] = g_strdup ("appsrc name=src0 ! m.sink_left "
      "appsrc name=src1 ! m.sink_right reldisp name=m ! fakesink sync=false");
  names[n_pipelines] = "compositor side-by-side";
  inputs[n_pipelines] = &i420;
  descriptions[n_pipelines++] = g_strdup_printf ("appsrc name=src0 ! "
      "m.sink_0 appsrc name=src1 ! m.sink_1 compositor name=m "
      "sink_1::xpos=%d ! video/x-raw,width=%d,height=%d ! fakesink sync=false",
      WIDTH, 2 * WIDTH, HEIGHT);
  names[n_pipelines] = "reldisp output=left";
  inputs[n_pipelines] = &i420;
  descriptions[n_pipelines++] = g_strdup ("appsrc name=src0 ! m.sink_left "
      "appsrc name=src1 ! m.sink_right reldisp name=m output=left ! "
      "fakesink sync=false");
  if (gst_registry_check_feature_version (gst_registry_get (), "disparity",
          1, 0, 0)) {
    render_footage (&rgb, "RGB");
    names[n_pipelines] = "opencv disparity (RGB)";
    inputs[n_pipelines] = &rgb;
    descriptions[n_pipelines++] = g_strdup ("appsrc name=src0 ! m.sink_left "
        "appsrc name=src1 ! m.sink_right disparity name=m ! "
        "fakesink sync=false");
  } else {
    g_print ("the opencv plugin's disparity element is not installed: "
        "not measured\n");
  }

  if (soak_only) {
    /* The soak as a test: a bounded growth of resident memory. */
    g_print ("resident memory of reldisp over %" G_GUINT64_FORMAT
        " frames at %dx%d\n| frames | VmRSS (KiB) |\n| --- | --- |\n", soak,
        WIDTH, HEIGHT);
    run (descriptions[0], &i420, soak, soak / 10);
    g_print ("growth after warm-up: %ld KiB (allowed %ld)\n",
        rss_peak - rss_after_warm_up, max_growth_kib);
    return rss_after_warm_up > 0 &&
        rss_peak - rss_after_warm_up <= max_growth_kib ? 0 : 1;
  }
  for (i = 0; i < reps; i++)
    for (p = 0; p < n_pipelines; p++)
      times[p][i] = run (descriptions[p], inputs[p], frames, 0);

  g_print ("\n%dx%d I420 per camera, %" G_GUINT64_FORMAT
      " frames, %d repetitions\n", WIDTH, HEIGHT, frames, reps);
  g_print ("| pipeline | median ms/frame | min | max |\n"
      "| --- | --- | --- | --- |\n");
  for (p = 0; p < n_pipelines; p++) {
    qsort (times[p], reps, sizeof (gdouble), compare);
    g_print ("| %s | %.3f | %.3f | %.3f |\n", names[p], times[p][reps / 2],
        times[p][0], times[p][reps - 1]);
  }
  g_print ("reldisp side-by-side / compositor = %.2fx (target <= 1.3x)\n",
      times[0][reps / 2] / times[1][reps / 2]);

  if (soak > 0) {
    g_print ("\nresident memory of reldisp over %" G_GUINT64_FORMAT
        " frames\n| frames | VmRSS (KiB) |\n| --- | --- |\n", soak);
    run (descriptions[0], &i420, soak, soak / 10);
  }
  return 0;
}
