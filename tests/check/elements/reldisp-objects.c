/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * reldisp beyond the paper, through pipelines of the test source: several
 * objects in the message and the meta, smoothing, the calibrate signal and
 * the alignment estimates.
 */

#include "reldisp-helpers.h"

static gchar *
stereo_pipeline (const gchar * scenario, const gchar * src_extra,
    guint frames, const gchar * reldisp_extra)
{
  return g_strdup_printf ("reldisptestsrc view=left scenario=%s %s "
      "num-buffers=%u ! video/x-raw,format=GRAY8,width=640,height=480,"
      "framerate=30/1 ! r.sink_left "
      "reldisptestsrc view=right scenario=%s %s num-buffers=%u ! "
      "video/x-raw,format=GRAY8,width=640,height=480,framerate=30/1 ! "
      "r.sink_right reldisp name=r baseline=0.08 hfov=60 %s ! "
      "fakesink name=sink", scenario, src_extra, frames, scenario,
      src_extra, frames, reldisp_extra);
}

/* The text of the last warning run_pipeline() saw (NULL: none). */
static gchar *last_warning;

static void
keep_warning (const gchar * text, G_GNUC_UNUSED gpointer data)
{
  g_free (last_warning);
  last_warning = g_strdup (text);
}

/* Runs a pipeline to EOS, handing every element message to on_message. */
static void
run_pipeline (GstElement * pipeline,
    void (*on_message) (const GstStructure * s, gpointer data), gpointer data)
{
  run_pipeline_to_eos (pipeline, on_message, keep_warning, data);
}

typedef struct
{
  guint messages;
  guint two_valid;
  guint max_objects_seen;
  guint ids[2];
  gboolean fields_ok;
  /* Objects listed, those valid, and the least confidence of a valid one. */
  guint listed;
  guint valid;
  gdouble least_valid_confidence;
  /* Held objects listed (held > 0), and whether each was not valid, with
   * a depth and no confidence. */
  guint held;
  gboolean held_ok;
} ObjectsSeen;

static void
objects_seen_init (ObjectsSeen * seen)
{
  memset (seen, 0, sizeof (*seen));
  seen->fields_ok = TRUE;
  seen->held_ok = TRUE;
  /* Above any confidence. */
  seen->least_valid_confidence = 2.0;
}

static void
count_objects (const GstStructure * s, gpointer data)
{
  ObjectsSeen *seen = data;
  const GValue *list;
  guint i, n, valid = 0;

  if (!gst_structure_has_name (s, "reldisp"))
    return;
  seen->messages++;
  list = gst_structure_get_value (s, "objects");
  fail_unless (list != NULL && GST_VALUE_HOLDS_LIST (list));
  n = gst_value_list_get_size (list);
  seen->max_objects_seen = MAX (seen->max_objects_seen, n);
  for (i = 0; i < n; i++) {
    const GstStructure *o =
        gst_value_get_structure (gst_value_list_get_value (list, i));
    gboolean ok = FALSE;
    guint id, held = 0;
    gdouble d, raw, confidence = -1.0, distance = 0.0;

    fail_unless (gst_structure_has_name (o, "object"));
    seen->fields_ok &= gst_structure_get_uint (o, "id", &id) &&
        gst_structure_get_double (o, "disparity", &d) &&
        gst_structure_get_double (o, "raw-disparity", &raw) &&
        gst_structure_get_double (o, "confidence", &confidence) &&
        gst_structure_get_boolean (o, "valid", &ok) &&
        gst_structure_get_uint (o, "held", &held) &&
        gst_structure_has_field (o, "left-box") &&
        gst_structure_has_field (o, "right-box") &&
        gst_structure_get_double (o, "distance", &distance);
    valid += ok;
    if (held) {
      seen->held++;
      seen->held_ok &= !ok && confidence == 0.0 && d > 0.0 &&
          isfinite (distance) && distance > 0.0;
    }
    seen->listed++;
    if (ok)
      seen->least_valid_confidence =
          MIN (seen->least_valid_confidence, confidence);
    /* Something measured is believed somewhat, nothing else at all. */
    fail_unless (ok ? confidence > 0.0 && confidence <= 1.0 :
        confidence == 0.0, "confidence %f (valid %d)", confidence, ok);
    if (i == 0) {
      guint top_id;
      gdouble top_d;

      /* The top-level fields are the first (nearest valid) object's. */
      fail_unless (gst_structure_get_uint (s, "id", &top_id));
      fail_unless_equals_int (top_id, id);
      fail_unless (gst_structure_get_double (s, "disparity", &top_d));
      fail_unless_equals_float (top_d, ok || held ? d : 0.0);
    }
    if (i < 2 && ok)
      seen->ids[i] = id;
  }
  seen->two_valid += valid >= 2;
  seen->valid += valid;
}

static GstPadProbeReturn
check_meta (G_GNUC_UNUSED GstPad * pad, GstPadProbeInfo * info, gpointer data)
{
  GstBuffer *buf = GST_PAD_PROBE_INFO_BUFFER (info);
  GstRelDispMeta *meta = gst_buffer_get_reldisp_meta (buf);
  guint *with_two = data;
  guint n, i;

  fail_unless (meta != NULL);
  n = gst_reldisp_meta_get_n_objects (meta);
  fail_unless (gst_reldisp_meta_get_object (meta, n) == NULL);
  for (i = 0; i < n; i++) {
    const GstRelDispObject *o = gst_reldisp_meta_get_object (meta, i);

    fail_unless (o != NULL && o->id > 0);
    fail_unless (o->left_box[2] > o->left_box[0]);
    if (o->valid)
      fail_unless (isfinite (o->distance) && o->distance > 0.0);
    fail_unless (o->valid ? o->confidence > 0.0 && o->confidence <= 1.0 :
        o->confidence == 0.0);
  }
  if (n > 0)
    fail_unless_equals_float (meta->confidence, meta->objects[0].confidence);
  if (n >= 2 && meta->objects[0].valid && meta->objects[1].valid) {
    (*with_two)++;
    /* Nearest first. */
    fail_unless (meta->objects[0].disparity >= meta->objects[1].disparity);
    fail_unless_equals_float (meta->disparity, meta->objects[0].disparity);
  }
  return GST_PAD_PROBE_OK;
}

GST_START_TEST (test_two_objects_in_message_and_meta)
{
  gchar *desc = stereo_pipeline ("two", "", 90, "");
  GstElement *pipeline = gst_parse_launch (desc, NULL);
  GstElement *sink = gst_bin_get_by_name (GST_BIN (pipeline), "sink");
  GstPad *pad = gst_element_get_static_pad (sink, "sink");
  ObjectsSeen seen;
  guint with_two = 0;

  objects_seen_init (&seen);
  fail_unless (pipeline != NULL);
  gst_pad_add_probe (pad, GST_PAD_PROBE_TYPE_BUFFER, check_meta, &with_two,
      NULL);
  run_pipeline (pipeline, count_objects, &seen);
  GST_INFO ("%u messages, %u with two valid objects, meta %u", seen.messages,
      seen.two_valid, with_two);
  fail_unless_equals_int (seen.messages, 90);
  fail_unless (seen.fields_ok);
  fail_unless (seen.two_valid >= 60, "%u of 90 with both figures",
      seen.two_valid);
  fail_unless_equals_int (with_two, seen.two_valid);
  fail_unless (seen.ids[0] != seen.ids[1]);
  gst_object_unref (pad);
  gst_object_unref (sink);
  gst_object_unref (pipeline);
  g_free (desc);
}

GST_END_TEST;

GST_START_TEST (test_max_objects_and_paper_mode)
{
  const gchar *extras[] = { "max-objects=1", "separate-objects=false" };
  guint k;

  for (k = 0; k < G_N_ELEMENTS (extras); k++) {
    gchar *desc = stereo_pipeline ("two", "", 45, extras[k]);
    GstElement *pipeline = gst_parse_launch (desc, NULL);
    ObjectsSeen seen;

    objects_seen_init (&seen);
    run_pipeline (pipeline, count_objects, &seen);
    fail_unless_equals_int (seen.max_objects_seen, 1);
    fail_unless_equals_int (seen.two_valid, 0);
    gst_object_unref (pipeline);
    g_free (desc);
  }
}

GST_END_TEST;

/* Objects below min-confidence are still listed, but not valid: with 0.9
 * every object with one pair (confidence at most 0.7) is withheld. */
GST_START_TEST (test_min_confidence)
{
  const gdouble levels[] = { 0.0, 0.9 };
  ObjectsSeen seen[2];
  guint k;

  for (k = 0; k < G_N_ELEMENTS (levels); k++) {
    gchar *extra = g_strdup_printf ("min-confidence=%g", levels[k]);
    gchar *desc = stereo_pipeline ("two", "", 60, extra);
    GstElement *pipeline = gst_parse_launch (desc, NULL);

    fail_unless (pipeline != NULL);
    objects_seen_init (&seen[k]);
    run_pipeline (pipeline, count_objects, &seen[k]);
    fail_unless (seen[k].fields_ok);
    GST_INFO ("min-confidence %g: %u listed, %u valid, least %f", levels[k],
        seen[k].listed, seen[k].valid, seen[k].least_valid_confidence);
    fail_unless (seen[k].valid > 0);
    fail_unless (seen[k].least_valid_confidence >= levels[k]);
    gst_object_unref (pipeline);
    g_free (desc);
    g_free (extra);
  }
  fail_unless (seen[0].least_valid_confidence < levels[1]);
  fail_unless (seen[1].valid < seen[0].valid);
  fail_unless (seen[1].listed > seen[1].valid);
}

GST_END_TEST;

/* Held objects (a waving arm at the turn of its wave, the far figure of
 * the crowd) are listed, not valid, at a depth and a distance, as many in
 * the meta as in the messages; with hold-time=0 none is. */
static GstPadProbeReturn
count_held_in_meta (G_GNUC_UNUSED GstPad * pad, GstPadProbeInfo * info,
    gpointer data)
{
  GstRelDispMeta *meta =
      gst_buffer_get_reldisp_meta (GST_PAD_PROBE_INFO_BUFFER (info));
  guint *held = data;
  guint i;

  fail_unless (meta != NULL);
  for (i = 0; i < gst_reldisp_meta_get_n_objects (meta); i++) {
    const GstRelDispObject *o = gst_reldisp_meta_get_object (meta, i);

    if (!o->held)
      continue;
    (*held)++;
    fail_unless (!o->valid && o->disparity > 0.0 && isfinite (o->distance));
  }
  return GST_PAD_PROBE_OK;
}

GST_START_TEST (test_hold_time)
{
  const gchar *extras[] = { "", "hold-time=0" };
  guint k;

  for (k = 0; k < G_N_ELEMENTS (extras); k++) {
    gchar *desc = stereo_pipeline ("crowd", "noise=1", 150, extras[k]);
    GstElement *pipeline = gst_parse_launch (desc, NULL);
    GstElement *sink = gst_bin_get_by_name (GST_BIN (pipeline), "sink");
    GstPad *pad = gst_element_get_static_pad (sink, "sink");
    ObjectsSeen seen;
    guint held_in_meta = 0;

    objects_seen_init (&seen);
    gst_pad_add_probe (pad, GST_PAD_PROBE_TYPE_BUFFER, count_held_in_meta,
        &held_in_meta, NULL);
    run_pipeline (pipeline, count_objects, &seen);
    GST_INFO ("%s: %u held of %u listed, %u in the meta", extras[k],
        seen.held, seen.listed, held_in_meta);
    fail_unless (seen.fields_ok);
    fail_unless (seen.held_ok);
    fail_unless_equals_int (held_in_meta, seen.held);
    if (k == 0)
      fail_unless (seen.held >= 5, "%u held", seen.held);
    else
      fail_unless_equals_int (seen.held, 0);
    gst_object_unref (pad);
    gst_object_unref (sink);
    gst_object_unref (pipeline);
    g_free (desc);
  }
}

GST_END_TEST;

typedef struct
{
  GstElement *reldisp;
  guint frames;
  gboolean calibrated_ok;
  gboolean early_refused;
  guint calibrated_messages;
  gdouble offset_in_message;
  gdouble distances_sum;
  guint distances;
} Calibration;

static void
calibrate_on_message (const GstStructure * s, gpointer data)
{
  Calibration *c = data;

  if (gst_structure_has_name (s, "reldisp-calibrated")) {
    c->calibrated_messages++;
    fail_unless (gst_structure_get_double (s, "disparity-offset",
            &c->offset_in_message));
    fail_unless (gst_structure_has_field (s, "distance-scale"));
    return;
  }
  if (!gst_structure_has_name (s, "reldisp"))
    return;
  c->frames++;
  if (c->frames == 40) {
    /* From the application thread, as a user would. */
    g_signal_emit_by_name (c->reldisp, "calibrate", 2.0, &c->calibrated_ok);
  }
  if (c->frames > 50) {
    gboolean valid;
    gdouble distance;

    if (gst_structure_get_boolean (s, "valid", &valid) && valid &&
        gst_structure_get_double (s, "distance", &distance)) {
      c->distances_sum += distance;
      c->distances++;
    }
  }
}

GST_START_TEST (test_calibrate_signal)
{
  gchar *desc = stereo_pipeline ("stand", "distance=2 convergence=1", 90,
      "smoothing=0.25");
  GstElement *pipeline = gst_parse_launch (desc, NULL);
  Calibration c = { 0 };
  gdouble offset = 0.0;
  GstBus *bus;
  GstMessage *warning;
  gboolean ok = TRUE;

  c.reldisp = gst_bin_get_by_name (GST_BIN (pipeline), "r");
  /* Not running yet: refused with a warning that says why. */
  g_signal_emit_by_name (c.reldisp, "calibrate", 2.0, &ok);
  fail_if (ok);
  bus = gst_element_get_bus (pipeline);
  warning = gst_bus_pop_filtered (bus, GST_MESSAGE_WARNING);
  fail_unless (warning != NULL);
  {
    GError *err = NULL;

    gst_message_parse_warning (warning, &err, NULL);
    fail_unless (strstr (err->message, "calibrate") != NULL, "%s",
        err->message);
    g_error_free (err);
  }
  gst_message_unref (warning);
  gst_object_unref (bus);

  run_pipeline (pipeline, calibrate_on_message, &c);
  fail_unless (c.calibrated_ok);
  fail_unless_equals_int (c.calibrated_messages, 1);
  g_object_get (c.reldisp, "disparity-offset", &offset, NULL);
  fail_unless_equals_float (offset, c.offset_in_message);
  fail_unless (fabs (offset) > 5.0, "offset %f", offset);
  fail_unless (c.distances >= 20);
  GST_INFO ("after calibration: %.3f m", c.distances_sum / c.distances);
  fail_unless (fabs (c.distances_sum / c.distances - 2.0) <= 0.06,
      "mean distance %f", c.distances_sum / c.distances);
  gst_object_unref (c.reldisp);
  gst_object_unref (pipeline);
  g_free (desc);
}

GST_END_TEST;

typedef struct
{
  gboolean known;
  gdouble estimate;
  guint with_estimate;
  /* Analysed frames, their last vertical-offset-used, and those in the
   * second half (after frame 120) with a valid measurement. */
  guint analysed;
  gdouble used;
  guint valid_late;
} Alignment;

static void
read_alignment (const GstStructure * s, gpointer data)
{
  Alignment *a = data;

  if (!gst_structure_has_name (s, "reldisp"))
    return;
  if (gst_structure_get_double (s, "vertical-offset-estimate", &a->estimate)) {
    a->known = TRUE;
    a->with_estimate++;
  }
  if (gst_structure_get_double (s, "vertical-offset-used", &a->used)) {
    gboolean valid = FALSE;

    a->analysed++;
    if (a->analysed > 120 && gst_structure_get_boolean (s, "valid", &valid)
        && valid)
      a->valid_late++;
  }
}

/* The estimate is there within the tolerance (6 px) and beyond it (20 px,
 * where every object is refused until the offset is allowed for).  It is
 * used in place of vertical-offset, so that the walker is measured at 20
 * px too; with estimate-vertical-offset off, nothing is measured once the
 * estimate shows the offset (before, the walker cut at the top and bottom
 * and movers found inside regions stood in 49 of the last 120 frames) and
 * a warning says what to set instead. */
GST_START_TEST (test_vertical_offset_estimate)
{
  static const gdouble shifts[] = { 6.0, 20.0 };
  guint i, estimating;

  for (i = 0; i < G_N_ELEMENTS (shifts); i++)
    for (estimating = 0; estimating < 2; estimating++) {
      gchar *shift = g_strdup_printf ("vertical-shift=%g", shifts[i]);
      gchar *desc = stereo_pipeline ("walk", shift, 240,
          estimating ? "" : "estimate-vertical-offset=false");
      GstElement *pipeline = gst_parse_launch (desc, NULL);
      Alignment a = { 0 };
      const gboolean beyond = shifts[i] > 12.0;

      g_clear_pointer (&last_warning, g_free);
      run_pipeline (pipeline, read_alignment, &a);
      fail_unless (a.known, "no estimate at a shift of %g px", shifts[i]);
      fail_unless (a.with_estimate >= 120, "%u messages with the estimate",
          a.with_estimate);
      fail_unless (fabs (a.estimate + shifts[i]) <= 1.0, "estimate %f at %g",
          a.estimate, shifts[i]);
      fail_unless (a.analysed >= 200, "%u analysed frames", a.analysed);
      if (estimating) {
        /* The estimate as it stood before the last frame. */
        fail_unless (fabs (a.used - a.estimate) <= 0.25, "used %f, estimate "
            "%f", a.used, a.estimate);
      } else {
        fail_unless_equals_float (a.used, 0.0);
      }
      if (beyond && !estimating) {
        fail_unless (last_warning != NULL, "no warning at %g px", shifts[i]);
        fail_unless (strstr (last_warning, "vertical-offset=") != NULL, "%s",
            last_warning);
        fail_unless (a.valid_late == 0, "valid in %u of the last %u frames "
            "at %g px", a.valid_late, a.analysed - 120, shifts[i]);
      } else {
        fail_unless (last_warning == NULL, "%s", last_warning);
        fail_unless (a.valid_late >= 100, "valid in %u of the last %u frames "
            "at %g px", a.valid_late, a.analysed - 120, shifts[i]);
      }
      g_clear_pointer (&last_warning, g_free);
      gst_object_unref (pipeline);
      g_free (desc);
      g_free (shift);
    }
}

GST_END_TEST;

/* A combination no single property range can refuse: an ERROR that names
 * it, not a crash or a silent default. */
GST_START_TEST (test_disparity_range_contradiction)
{
  gchar *desc = stereo_pipeline ("walk", "", 10,
      "min-disparity=50 max-disparity=10");
  GstElement *pipeline = gst_parse_launch (desc, NULL);
  GstBus *bus = gst_element_get_bus (pipeline);
  GstMessage *msg;
  GError *err = NULL;
  gchar *debug = NULL;

  fail_unless (gst_element_set_state (pipeline, GST_STATE_PLAYING) !=
      GST_STATE_CHANGE_FAILURE);
  msg = gst_bus_timed_pop_filtered (bus, 30 * GST_SECOND,
      GST_MESSAGE_ERROR | GST_MESSAGE_EOS);
  fail_unless (msg != NULL && GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR);
  gst_message_parse_error (msg, &err, &debug);
  fail_unless (strstr (err->message, "max_disparity") != NULL, "%s",
      err->message);
  fail_unless (strstr (debug, "reldisp_analyzer_set_params") != NULL, "%s",
      debug);
  g_error_free (err);
  g_free (debug);
  gst_message_unref (msg);
  gst_element_set_state (pipeline, GST_STATE_NULL);
  gst_object_unref (bus);
  gst_object_unref (pipeline);
  g_free (desc);
}

GST_END_TEST;

static Suite *
reldisp_objects_suite (void)
{
  Suite *s = suite_create ("reldisp-objects");
  TCase *tc = tcase_create ("general");

  suite_add_tcase (s, tc);
  tcase_set_timeout (tc, 120);
  tcase_add_test (tc, test_two_objects_in_message_and_meta);
  tcase_add_test (tc, test_max_objects_and_paper_mode);
  tcase_add_test (tc, test_min_confidence);
  tcase_add_test (tc, test_hold_time);
  tcase_add_test (tc, test_calibrate_signal);
  tcase_add_test (tc, test_vertical_offset_estimate);
  tcase_add_test (tc, test_disparity_range_contradiction);
  return s;
}

GST_CHECK_MAIN (reldisp_objects);
