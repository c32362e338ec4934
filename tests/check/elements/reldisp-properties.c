/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * reldisp's properties: every range a property allows is one the core
 * accepts, controlled properties follow their control source, and every
 * number says its unit.
 */

#include <gst/controller/gstdirectcontrolbinding.h>
#include <gst/controller/gstinterpolationcontrolsource.h>

#include "reldisp-helpers.h"

static gboolean
is_numeric (GParamSpec * pspec)
{
  return G_IS_PARAM_SPEC_INT (pspec) || G_IS_PARAM_SPEC_UINT (pspec) ||
      G_IS_PARAM_SPEC_DOUBLE (pspec) || G_IS_PARAM_SPEC_UINT64 (pspec);
}

/* The property's own ends, as a GValue of its type. */
static void
extreme_value (GParamSpec * pspec, gboolean maximum, GValue * value)
{
  g_value_init (value, pspec->value_type);
  if (G_IS_PARAM_SPEC_INT (pspec))
    g_value_set_int (value, maximum ? G_PARAM_SPEC_INT (pspec)->maximum :
        G_PARAM_SPEC_INT (pspec)->minimum);
  else if (G_IS_PARAM_SPEC_UINT (pspec))
    g_value_set_uint (value, maximum ? G_PARAM_SPEC_UINT (pspec)->maximum :
        G_PARAM_SPEC_UINT (pspec)->minimum);
  else
    g_value_set_double (value, maximum ?
        G_PARAM_SPEC_DOUBLE (pspec)->maximum :
        G_PARAM_SPEC_DOUBLE (pspec)->minimum);
}

static void
assert_no_error (GstBus * bus, const gchar * what)
{
  GstMessage *msg = gst_bus_pop_filtered (bus, GST_MESSAGE_ERROR);

  if (msg) {
    GError *err = NULL;
    gchar *debug = NULL;

    gst_message_parse_error (msg, &err, &debug);
    fail ("%s: %s (%s)", what, err->message, debug);
  }
}

/* Each of the core's parameters at either end of its property's range is
 * taken by the core: the element's ranges and the core's check agree. */
GST_START_TEST (test_ranges_within_the_cores_check)
{
  GstElement *probe = gst_element_factory_make ("reldisp", NULL);
  guint n, p, checked = 0;
  GParamSpec **specs =
      g_object_class_list_properties (G_OBJECT_GET_CLASS (probe), &n);

  for (p = 0; p < n; p++) {
    GParamSpec *pspec = specs[p];
    gint end;

    if (pspec->owner_type != G_OBJECT_TYPE (probe) || !is_numeric (pspec) ||
        G_IS_PARAM_SPEC_UINT64 (pspec))
      continue;
    for (end = 0; end < 2; end++) {
      Stereo st = stereo_new (FALSE);
      GValue value = G_VALUE_INIT;
      gchar *contents, *what;
      gint i;

      extreme_value (pspec, end == 1, &value);
      contents = g_strdup_value_contents (&value);
      what = g_strdup_printf ("%s=%s", pspec->name, contents);
      g_free (contents);
      g_object_set_property (G_OBJECT (st.left->element), pspec->name, &value);
      /* The lens terms are in coordinates normalised by the focal length,
       * which comes from hfov: they need it (the next test). */
      if (g_str_has_prefix (pspec->name, "k"))
        g_object_set (st.left->element, "hfov", 60.0, NULL);
      stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);
      for (i = 0; i < 3; i++) {
        push_pair (&st, i, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
        gst_buffer_unref (gst_harness_pull (st.left));
      }
      assert_no_error (st.bus, what);
      g_value_unset (&value);
      g_free (what);
      stereo_free (&st);
      checked++;
    }
  }
  /* 20 numeric core parameters, both ends. */
  fail_unless (checked >= 40, "%u ends checked", checked);
  g_free (specs);
  gst_object_unref (probe);
}

GST_END_TEST;

/* k1 without hfov cannot be applied: the element says so, naming both. */
GST_START_TEST (test_lens_distortion_needs_hfov)
{
  Stereo st = stereo_new (FALSE);
  GstMessage *msg;
  GError *err = NULL;
  gchar *debug = NULL;

  g_object_set (st.left->element, "k1", -0.2, NULL);
  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);
  fail_unless_equals_int (gst_harness_push (st.left, make_frame (0, 0,
              GST_VIDEO_FORMAT_GRAY8, WIDTH, HEIGHT, T (0), DUR (0, 1))),
      GST_FLOW_OK);
  gst_harness_push (st.right, make_frame (1, 0, GST_VIDEO_FORMAT_GRAY8, WIDTH,
          HEIGHT, T (0), DUR (0, 1)));
  msg = gst_bus_timed_pop_filtered (st.bus, 10 * GST_SECOND, GST_MESSAGE_ERROR);
  fail_unless (msg != NULL, "no error for k1 without hfov");
  gst_message_parse_error (msg, &err, &debug);
  fail_unless (strstr (err->message, "k1") && strstr (err->message, "hfov"),
      "the error does not name k1 and hfov: %s", err->message);
  fail_unless (debug && strstr (debug, "reldisp_analyzer_set_params"),
      "the debug text does not name the call: %s", debug);
  g_error_free (err);
  g_free (debug);
  gst_message_unref (msg);
  stereo_free (&st);
}

GST_END_TEST;

/* A control source on threshold: from frame 4 on it is 250, far above the
 * moving rectangle's contrast, and nothing is measured any more. */
GST_START_TEST (test_controlled_property_takes_effect)
{
  Stereo st = stereo_new (FALSE);
  GstControlSource *cs = gst_interpolation_control_source_new ();
  GstTimedValueControlSource *tvcs = (GstTimedValueControlSource *) cs;
  gint i, threshold = -1;
  guint valid_before = 0, valid_after = 0;

  g_object_set (cs, "mode", GST_INTERPOLATION_MODE_NONE, NULL);
  fail_unless (gst_timed_value_control_source_set (tvcs, 0, 0.0));
  fail_unless (gst_timed_value_control_source_set (tvcs, T (4), 250.0));
  fail_unless (gst_object_add_control_binding (GST_OBJECT (st.left->element),
          gst_direct_control_binding_new_absolute (GST_OBJECT
              (st.left->element), "threshold", cs)));

  stereo_set_caps (&st, "GRAY8", "GRAY8", WIDTH, HEIGHT, 30, 30);
  for (i = 0; i < 8; i++) {
    GstStructure *msg;

    push_pair (&st, i, GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_GRAY8);
    gst_buffer_unref (gst_harness_pull (st.left));
    msg = pop_reldisp_message (st.bus);
    fail_unless (msg != NULL);
    if (i > 0 && i < 4)
      valid_before += get_boolean (msg, "valid");
    else if (i >= 4)
      valid_after += get_boolean (msg, "valid");
    gst_structure_free (msg);
  }
  g_object_get (st.left->element, "threshold", &threshold, NULL);
  fail_unless_equals_int (threshold, 250);
  fail_unless_equals_int (valid_before, 3);
  fail_unless_equals_int (valid_after, 0);
  assert_no_error (st.bus, "controlled threshold");
  gst_object_unref (cs);
  stereo_free (&st);
}

GST_END_TEST;

/* Words that name a unit or what is counted. */
static gboolean
names_a_unit (const gchar * blurb)
{
  static const gchar *units[] = {
    "pixel", "px", "metre", "degree", "second", "grey level", "hz",
    "objects", "standard deviation", "fraction", "times", "normalised",
  };
  gchar *lower = g_ascii_strdown (blurb, -1);
  gboolean found = FALSE;
  guint i;

  for (i = 0; i < G_N_ELEMENTS (units) && !found; i++)
    found = strstr (lower, units[i]) != NULL;
  g_free (lower);
  return found;
}

/* What gst-inspect-1.0 shows a user: each property explains itself in a
 * sentence, each number with its unit. */
GST_START_TEST (test_blurbs_name_units)
{
  static const gchar *elements[] = { "reldisp", "reldisptestsrc" };
  guint e;

  for (e = 0; e < G_N_ELEMENTS (elements); e++) {
    GstElement *element = gst_element_factory_make (elements[e], NULL);
    guint n, p, own = 0;
    GParamSpec **specs;

    fail_unless (element != NULL);
    specs = g_object_class_list_properties (G_OBJECT_GET_CLASS (element), &n);
    for (p = 0; p < n; p++) {
      const gchar *blurb = g_param_spec_get_blurb (specs[p]);
      gchar **words;

      if (specs[p]->owner_type != G_OBJECT_TYPE (element))
        continue;
      own++;
      words = g_strsplit (blurb, " ", -1);
      fail_unless (g_strv_length (words) >= 4, "%s.%s: \"%s\" is terse",
          elements[e], specs[p]->name, blurb);
      g_strfreev (words);
      if (is_numeric (specs[p]))
        fail_unless (names_a_unit (blurb), "%s.%s: \"%s\" names no unit",
            elements[e], specs[p]->name, blurb);
    }
    fail_unless (own >= 5);
    g_free (specs);
    gst_object_unref (element);
  }
}

GST_END_TEST;

static Suite *
reldisp_properties_suite (void)
{
  Suite *s = suite_create ("reldisp-properties");
  TCase *tc = tcase_create ("general");

  suite_add_tcase (s, tc);
  tcase_add_test (tc, test_ranges_within_the_cores_check);
  tcase_add_test (tc, test_lens_distortion_needs_hfov);
  tcase_add_test (tc, test_controlled_property_takes_effect);
  tcase_add_test (tc, test_blurbs_name_units);
  return s;
}

GST_CHECK_MAIN (reldisp_properties);
