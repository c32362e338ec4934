/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * reldisp's negotiation: both cameras the same size, any input format to
 * any output format, the output at the cameras' rate wherever downstream
 * takes it, and the output size of the output mode.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstreldisp-private.h"

GST_DEBUG_CATEGORY_EXTERN (gst_reldisp_debug);
#define GST_CAT_DEFAULT gst_reldisp_debug

/* GstVideoAggregator's class, whose negotiation these vfuncs refine. */
static gpointer
parent_class (void)
{
  return g_type_class_peek (GST_TYPE_VIDEO_AGGREGATOR);
}

/* The two pads' negotiated sizes; FALSE when either is not known yet. */
gboolean
gst_reldisp_get_input_sizes (GstRelDisp * self, gint widths[2], gint heights[2])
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
gboolean
gst_reldisp_get_negotiated_sizes (GstRelDisp * self, gint widths[2],
    gint heights[2])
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

void
gst_reldisp_post_size_mismatch (GstRelDisp * self, const gchar * where,
    gint widths[2], gint heights[2])
{
  GST_ELEMENT_ERROR (self, CORE, NEGOTIATION,
      ("The two cameras have different frame sizes: left %dx%d, right %dx%d. "
          "Add videoscale (and a capsfilter with one size) before reldisp so "
          "that both are the same.", widths[0], heights[0], widths[1],
          heights[1]),
      ("%s: sink_left is %dx%d but sink_right is %dx%d", where, widths[0],
          heights[0], widths[1], heights[1]));
}

/* The fastest camera's frame rate; FALSE when neither is known yet. */
static gboolean
get_input_rate (GstRelDisp * self, gint * fps_n, gint * fps_d)
{
  gdouble best_fps = 0.0;
  gint c;

  *fps_n = 0;
  *fps_d = 1;
  GST_OBJECT_LOCK (self);
  for (c = 0; c < 2; c++) {
    GstVideoInfo *info = &self->pads[c]->info;
    gdouble fps = 0.0;

    if (!info->finfo || GST_VIDEO_INFO_FPS_N (info) <= 0 ||
        GST_VIDEO_INFO_FPS_D (info) <= 0)
      continue;
    gst_util_fraction_to_double (GST_VIDEO_INFO_FPS_N (info),
        GST_VIDEO_INFO_FPS_D (info), &fps);
    if (fps > best_fps) {
      best_fps = fps;
      *fps_n = GST_VIDEO_INFO_FPS_N (info);
      *fps_d = GST_VIDEO_INFO_FPS_D (info);
    }
  }
  GST_OBJECT_UNLOCK (self);
  return *fps_n > 0;
}

/* Caps at the cameras' rate first, wherever downstream takes it: every
 * stereo pair is analysed only when reldisp outputs a frame for it, so a
 * slower display (videorate after reldisp) must not slow the analysis. */
static GstCaps *
prefer_input_rate (GstRelDisp * self, GstCaps * caps)
{
  GstCaps *at_rate, *possible;
  gint fps_n, fps_d;

  if (!caps || !get_input_rate (self, &fps_n, &fps_d))
    return caps;
  at_rate = gst_caps_copy (caps);
  gst_caps_set_simple (at_rate, "framerate", GST_TYPE_FRACTION, fps_n, fps_d,
      NULL);
  possible = gst_caps_intersect (at_rate, caps);
  gst_caps_unref (at_rate);
  if (gst_caps_is_empty (possible)) {
    GST_INFO_OBJECT (self, "downstream does not take %d/%d fps: pairs are "
        "analysed at the output rate", fps_n, fps_d);
    gst_caps_unref (possible);
    return caps;
  }
  return gst_caps_merge (possible, caps);
}

GstCaps *
gst_reldisp_update_caps (GstVideoAggregator * vagg, GstCaps * caps)
{
  GstRelDisp *self = GST_RELDISP (vagg);
  gint widths[2], heights[2];

  /* Judged on the negotiated caps, not on the buffers in use: when both
   * cameras change size, one pad's new buffer arrives before the other's. */
  if (gst_reldisp_get_negotiated_sizes (self, widths, heights) &&
      (widths[0] != widths[1] || heights[0] != heights[1])) {
    gst_reldisp_post_size_mismatch (self, "update_caps", widths, heights);
    return NULL;
  }
  return prefer_input_rate (self,
      GST_VIDEO_AGGREGATOR_CLASS (parent_class ())->update_caps (vagg, caps));
}

/* The output format: the left camera's (else the right's) where downstream
 * takes it, else what downstream prefers.  Unlike GstVideoAggregator's
 * choice, an input with alpha does not ask for an output with alpha:
 * reldisp shows the views side by side and blends nothing. */
void
gst_reldisp_find_best_format (GstVideoAggregator * vagg,
    GstCaps * downstream_caps, GstVideoInfo * best_info,
    gboolean * at_least_one_alpha)
{
  GstRelDisp *self = GST_RELDISP (vagg);
  gint c;

  GST_OBJECT_LOCK (self);
  for (c = 0; c < 2; c++) {
    GstVideoInfo *info = &self->pads[c]->info;
    GstCaps *possible;
    GstStructure *s;
    gboolean takes;

    if (!info->finfo
        || GST_VIDEO_INFO_FORMAT (info) == GST_VIDEO_FORMAT_UNKNOWN)
      continue;
    if (GST_VIDEO_INFO_HAS_ALPHA (info))
      *at_least_one_alpha = TRUE;
    possible = gst_video_info_to_caps (info);
    s = gst_caps_get_structure (possible, 0);
    gst_structure_remove_fields (s, "width", "height", "framerate",
        "pixel-aspect-ratio", "interlace-mode", "colorimetry", "chroma-site",
        NULL);
    takes = gst_caps_can_intersect (downstream_caps, possible);
    gst_caps_unref (possible);
    if (takes) {
      *best_info = *info;
      break;
    }
  }
  GST_OBJECT_UNLOCK (self);
}

/* Any input format converts to any output format (see find_best_format):
 * the caps a camera may send do not depend on what downstream takes, as
 * GstVideoAggregator's own answer makes them when it expects to blend. */
gboolean
gst_reldisp_sink_query (GstAggregator * agg, GstAggregatorPad * pad,
    GstQuery * query)
{
  if (GST_QUERY_TYPE (query) == GST_QUERY_CAPS) {
    GstCaps *filter, *caps = gst_pad_get_pad_template_caps (GST_PAD (pad));

    gst_query_parse_caps (query, &filter);
    if (filter) {
      GstCaps *both = gst_caps_intersect_full (filter, caps,
          GST_CAPS_INTERSECT_FIRST);

      gst_caps_unref (caps);
      caps = both;
    }
    gst_query_set_caps_result (query, caps);
    gst_caps_unref (caps);
    return TRUE;
  }
  return GST_AGGREGATOR_CLASS (parent_class ())->sink_query (agg, pad, query);
}

GstCaps *
gst_reldisp_fixate_src_caps (GstAggregator * agg, GstCaps * caps)
{
  GstRelDisp *self = GST_RELDISP (agg);
  gint widths[2], heights[2];
  gint width, height, views;
  gint best_fps_n, best_fps_d;
  GstRelDispOutput output;
  GstStructure *s;

  gst_reldisp_get_input_sizes (self, widths, heights);
  width = widths[0] > 0 ? widths[0] : widths[1];
  height = heights[0] > 0 ? heights[0] : heights[1];
  if (!get_input_rate (self, &best_fps_n, &best_fps_d)) {
    best_fps_n = 25;
    best_fps_d = 1;
  }

  GST_OBJECT_LOCK (self);
  output = self->settings.output;
  GST_OBJECT_UNLOCK (self);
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
