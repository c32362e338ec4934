/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * reldisp's report of a frame: the "reldisp" structure shared by the element
 * message and the custom meta, the summary over a message interval, and the
 * metas on the output buffer.  Every reported value is made from the core's
 * result in one place, object_of_result(); the rest only lays it out.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <string.h>

#include <gst/reldisp/reldisp.h>

#include "gstreldisp-private.h"

GST_DEBUG_CATEGORY_EXTERN (gst_reldisp_debug);
#define GST_CAT_DEFAULT gst_reldisp_debug

static void
box_of_motion (const ReldispCameraMotion * m, gdouble box[4])
{
  box[0] = m->x0;
  box[1] = m->y0;
  box[2] = m->x1;
  box[3] = m->y1;
}

/* An object's box in one camera, or the camera's whole motion when there is
 * no object. */
static const ReldispCameraMotion *
box_of (const ReldispResult * result, const ReldispObject * o, gint camera)
{
  if (o)
    return camera == RELDISP_CAMERA_LEFT ? &o->left : &o->right;
  return &result->cameras[camera];
}

/* The reported values of an object (NULL: none seen): what was not
 * measured reads 0 for a disparity and +inf for a distance. */
static void
object_of_result (const ReldispObject * o, gboolean has_distance,
    GstRelDispObject * out)
{
  memset (out, 0, sizeof (*out));
  out->relative_distance = INFINITY;
  out->distance = INFINITY;
  out->left_box[0] = out->left_box[1] = out->left_box[2] =
      out->left_box[3] = -1.0;
  memcpy (out->right_box, out->left_box, sizeof (out->right_box));
  if (!o)
    return;
  out->id = o->id;
  out->age = o->age;
  out->valid = o->valid != 0;
  out->leftmost_valid = o->leftmost_valid != 0;
  out->rightmost_valid = o->rightmost_valid != 0;
  out->leftmost_disparity = o->leftmost_disparity;
  out->rightmost_disparity = o->rightmost_disparity;
  out->vertical_offset = o->vertical_offset;
  out->held = o->held;
  if (o->valid) {
    out->raw_disparity = o->raw_disparity;
    out->confidence = o->confidence;
  }
  /* A held object's depth is its last measurement's. */
  if (o->valid || o->held) {
    out->disparity = o->disparity;
    out->relative_distance = o->relative_distance;
    if (has_distance)
      out->distance = o->distance;
  }
  box_of_motion (&o->left, out->left_box);
  box_of_motion (&o->right, out->right_box);
}

static void
set_box (GstStructure * s, const gchar * field, const gdouble box[4])
{
  GValue array = G_VALUE_INIT;
  GValue v = G_VALUE_INIT;
  gint i;

  gst_value_array_init (&array, 4);
  g_value_init (&v, G_TYPE_DOUBLE);
  for (i = 0; i < 4; i++) {
    g_value_set_double (&v, box[i]);
    gst_value_array_append_value (&array, &v);
  }
  gst_structure_take_value (s, field, &array);
  g_value_unset (&v);
}

/* The measurement fields, the same at the top level (the nearest object)
 * and in each entry of `objects`. */
static void
set_object_fields (GstStructure * s, const GstRelDispObject * o,
    gboolean has_distance)
{
  gst_structure_set (s,
      "id", G_TYPE_UINT, o->id,
      "age", G_TYPE_UINT, o->age,
      "valid", G_TYPE_BOOLEAN, o->valid,
      "disparity", G_TYPE_DOUBLE, o->disparity,
      "raw-disparity", G_TYPE_DOUBLE, o->raw_disparity,
      "confidence", G_TYPE_DOUBLE, o->confidence,
      "leftmost-valid", G_TYPE_BOOLEAN, o->leftmost_valid,
      "rightmost-valid", G_TYPE_BOOLEAN, o->rightmost_valid,
      "leftmost-disparity", G_TYPE_DOUBLE, o->leftmost_disparity,
      "rightmost-disparity", G_TYPE_DOUBLE, o->rightmost_disparity,
      "relative-distance", G_TYPE_DOUBLE, o->relative_distance,
      "vertical-offset", G_TYPE_DOUBLE, o->vertical_offset,
      "held", G_TYPE_UINT, o->held, NULL);
  if (has_distance)
    gst_structure_set (s, "distance", G_TYPE_DOUBLE, o->distance, NULL);
}

static void
set_times (GstStructure * s, const GstRelDispTimes * times)
{
  gst_structure_set (s,
      "timestamp", G_TYPE_UINT64, times->timestamp,
      "stream-time", G_TYPE_UINT64, times->stream_time,
      "running-time", G_TYPE_UINT64, times->running_time,
      "duration", G_TYPE_UINT64, times->duration, NULL);
}

GstStructure *
gst_reldisp_structure_of_result (const ReldispResult * result,
    const GstRelDispTimes * times, gboolean has_distance)
{
  const ReldispObject *o = result->n_objects > 0 ? &result->objects[0] : NULL;
  const ReldispCameraMotion *left = &result->cameras[RELDISP_CAMERA_LEFT];
  const ReldispCameraMotion *right = &result->cameras[RELDISP_CAMERA_RIGHT];
  const ReldispAlignment *alignment = &result->alignment;
  GValue objects = G_VALUE_INIT;
  guint unmatched[2] = { 0, 0 };
  GstRelDispObject nearest;
  GstStructure *s;
  guint i;
  gint c;

  for (c = 0; c < 2; c++)
    for (i = 0; i < result->n_regions[c]; i++)
      unmatched[c] += result->regions[c][i].object < 0;

  s = gst_structure_new_empty ("reldisp");
  set_times (s, times);
  object_of_result (o, has_distance, &nearest);
  set_object_fields (s, &nearest, has_distance);
  gst_structure_set (s,
      "left-motion", G_TYPE_BOOLEAN, left->motion != 0,
      "right-motion", G_TYPE_BOOLEAN, right->motion != 0,
      "state", G_TYPE_STRING, reldisp_frame_state_to_string (result->state),
      "brightness-change", G_TYPE_BOOLEAN, left->brightness_change ||
      right->brightness_change,
      "left-brightness-gain", G_TYPE_DOUBLE, left->brightness_gain,
      "right-brightness-gain", G_TYPE_DOUBLE, right->brightness_gain,
      "left-unmatched", G_TYPE_UINT, unmatched[RELDISP_CAMERA_LEFT],
      "right-unmatched", G_TYPE_UINT, unmatched[RELDISP_CAMERA_RIGHT], NULL);
  for (c = 0; c < 2; c++) {
    gdouble box[4];

    if (!result->cameras[c].motion)
      continue;
    box_of_motion (box_of (result, o, c), box);
    set_box (s, c == RELDISP_CAMERA_LEFT ? "left-box" : "right-box", box);
  }
  if (alignment->vertical_offset_known)
    gst_structure_set (s, "vertical-offset-estimate", G_TYPE_DOUBLE,
        alignment->vertical_offset, NULL);
  if (alignment->far_known)
    gst_structure_set (s, "far-disparity", G_TYPE_DOUBLE,
        alignment->far_disparity, NULL);
  if (alignment->time_offset_known)
    gst_structure_set (s, "time-offset-estimate", G_TYPE_INT64,
        alignment->time_offset_estimate_ns, NULL);
  if (result->state == RELDISP_FRAME_ANALYSED)
    gst_structure_set (s, "camera-skew", G_TYPE_INT64, result->skew_ns,
        "vertical-offset-used", G_TYPE_DOUBLE, alignment->vertical_offset_used,
        NULL);

  g_value_init (&objects, GST_TYPE_LIST);
  for (i = 0; i < result->n_objects; i++) {
    GValue v = G_VALUE_INIT;
    GstStructure *entry = gst_structure_new_empty ("object");
    GstRelDispObject object;

    object_of_result (&result->objects[i], has_distance, &object);
    set_object_fields (entry, &object, has_distance);
    set_box (entry, "left-box", object.left_box);
    set_box (entry, "right-box", object.right_box);
    g_value_init (&v, GST_TYPE_STRUCTURE);
    g_value_take_boxed (&v, entry);
    gst_value_list_append_and_take_value (&objects, &v);
  }
  gst_structure_take_value (s, "objects", &objects);
  return s;
}

void
gst_reldisp_summary_reset (GstRelDispSummary * sum)
{
  memset (sum, 0, sizeof (*sum));
  sum->first_pts = GST_CLOCK_TIME_NONE;
  sum->first_running_time = GST_CLOCK_TIME_NONE;
  sum->end_pts = GST_CLOCK_TIME_NONE;
}

void
gst_reldisp_summary_add (GstRelDispSummary * sum,
    const ReldispResult * result, const GstRelDispTimes * times)
{
  const ReldispObject *o = result->n_objects > 0 ? &result->objects[0] : NULL;
  gint c;

  if (sum->frames == 0) {
    sum->first_pts = times->timestamp;
    sum->first_running_time = times->running_time;
  }
  sum->frames++;
  if (GST_CLOCK_TIME_IS_VALID (times->timestamp))
    sum->end_pts = times->timestamp +
        (GST_CLOCK_TIME_IS_VALID (times->duration) ? times->duration : 0);
  sum->width = result->width;
  if (result->cameras[0].brightness_change ||
      result->cameras[1].brightness_change)
    sum->brightness_changes++;
  for (c = 0; c < 2; c++) {
    if (result->cameras[c].motion) {
      sum->have_box[c] = TRUE;
      box_of_motion (&result->cameras[c], sum->box[c]);
    }
  }
  if (!o)
    return;
  if (o->valid) {
    sum->valid_frames++;
    sum->disparity_sum += o->disparity;
    sum->raw_disparity_sum += o->raw_disparity;
    sum->confidence_sum += o->confidence;
    sum->offset_count++;
    sum->offset_sum += o->vertical_offset;
  }
  if (o->leftmost_valid) {
    sum->leftmost_count++;
    sum->leftmost_sum += o->leftmost_disparity;
  }
  if (o->rightmost_valid) {
    sum->rightmost_count++;
    sum->rightmost_sum += o->rightmost_disparity;
  }
}

static gdouble
mean_or_zero (gdouble sum, guint count)
{
  return count ? sum / count : 0.0;
}

GstStructure *
gst_reldisp_structure_of_summary (const GstRelDispSummary * sum,
    const ReldispParams * params, GstClockTime stream_time)
{
  GstRelDispObject mean;
  GstRelDispTimes times;
  gboolean has_distance;
  GstStructure *s;
  gint c;

  object_of_result (NULL, FALSE, &mean);
  mean.valid = sum->valid_frames > 0;
  mean.disparity = mean_or_zero (sum->disparity_sum, sum->valid_frames);
  mean.raw_disparity = mean_or_zero (sum->raw_disparity_sum, sum->valid_frames);
  mean.confidence = mean_or_zero (sum->confidence_sum, sum->valid_frames);
  mean.leftmost_valid = sum->leftmost_count > 0;
  mean.rightmost_valid = sum->rightmost_count > 0;
  mean.leftmost_disparity = mean_or_zero (sum->leftmost_sum,
      sum->leftmost_count);
  mean.rightmost_disparity = mean_or_zero (sum->rightmost_sum,
      sum->rightmost_count);
  mean.vertical_offset = mean_or_zero (sum->offset_sum, sum->offset_count);
  has_distance = reldisp_distance_from_disparity (params, sum->width,
      mean.disparity, &mean.relative_distance, &mean.distance);
  if (!mean.valid)
    mean.relative_distance = mean.distance = INFINITY;

  times.timestamp = sum->first_pts;
  times.stream_time = stream_time;
  times.running_time = sum->first_running_time;
  times.duration = GST_CLOCK_TIME_NONE;
  if (GST_CLOCK_TIME_IS_VALID (sum->first_pts) &&
      GST_CLOCK_TIME_IS_VALID (sum->end_pts))
    times.duration = sum->end_pts - sum->first_pts;

  s = gst_structure_new_empty ("reldisp");
  set_times (s, &times);
  set_object_fields (s, &mean, has_distance);
  gst_structure_set (s,
      "left-motion", G_TYPE_BOOLEAN, sum->have_box[0],
      "right-motion", G_TYPE_BOOLEAN, sum->have_box[1],
      "state", G_TYPE_STRING, "summary",
      "brightness-change", G_TYPE_BOOLEAN, sum->brightness_changes > 0,
      "frames", G_TYPE_UINT, sum->frames,
      "valid-frames", G_TYPE_UINT, sum->valid_frames, NULL);
  for (c = 0; c < 2; c++) {
    if (sum->have_box[c])
      set_box (s, c == 0 ? "left-box" : "right-box", sum->box[c]);
  }
  return s;
}

static gboolean
copy_field (GQuark field, const GValue * value, gpointer user_data)
{
  gst_structure_id_set_value (user_data, field, value);
  return TRUE;
}

static void
set_meta_nearest (GstRelDispMeta * meta, const GstRelDispObject * o)
{
  meta->valid = o->valid;
  meta->disparity = o->disparity;
  meta->confidence = o->confidence;
  meta->leftmost_valid = o->leftmost_valid;
  meta->rightmost_valid = o->rightmost_valid;
  meta->leftmost_disparity = o->leftmost_disparity;
  meta->rightmost_disparity = o->rightmost_disparity;
  meta->relative_distance = o->relative_distance;
  meta->distance = o->distance;
  meta->vertical_offset = o->vertical_offset;
}

static void
fill_meta (GstRelDispMeta * meta, const ReldispResult * result,
    const gint offsets[2], gboolean has_distance)
{
  const ReldispObject *o = result->n_objects > 0 ? &result->objects[0] : NULL;
  GstRelDispObject nearest;
  guint i;
  gint c, k;

  object_of_result (o, has_distance, &nearest);
  set_meta_nearest (meta, &nearest);
  meta->brightness_change =
      result->cameras[RELDISP_CAMERA_LEFT].brightness_change ||
      result->cameras[RELDISP_CAMERA_RIGHT].brightness_change;
  meta->camera_width = result->width;
  meta->camera_height = result->height;
  meta->has_distance = has_distance;
  meta->n_objects = MIN (result->n_objects, GST_RELDISP_MAX_OBJECTS);
  for (i = 0; i < meta->n_objects; i++)
    object_of_result (&result->objects[i], has_distance, &meta->objects[i]);
  meta->vertical_offset_known = result->alignment.vertical_offset_known;
  meta->vertical_offset_estimate = result->alignment.vertical_offset;
  meta->far_known = result->alignment.far_known;
  meta->far_disparity = result->alignment.far_disparity;
  meta->left_motion = result->cameras[RELDISP_CAMERA_LEFT].motion != 0;
  meta->right_motion = result->cameras[RELDISP_CAMERA_RIGHT].motion != 0;
  for (c = 0; c < 2; c++) {
    gdouble *box = c == 0 ? meta->left_box : meta->right_box;
    gdouble *frame_box = c == 0 ? meta->left_frame_box : meta->right_frame_box;

    if (!result->cameras[c].motion)
      continue;
    box_of_motion (box_of (result, o, c), box);
    if (offsets[c] < 0)
      continue;
    for (k = 0; k < 4; k++)
      frame_box[k] = box[k] + (k % 2 == 0 ? offsets[c] : 0);
  }
}

void
gst_reldisp_attach_metas (GstBuffer * outbuf, const ReldispResult * result,
    const gint offsets[2], gboolean has_distance, const GstStructure * mirror)
{
  const ReldispObject *o = result->n_objects > 0 ? &result->objects[0] : NULL;
  GstRelDispMeta *meta = gst_buffer_add_reldisp_meta (outbuf);
  GstCustomMeta *custom;
  gint c;

  if (meta)
    fill_meta (meta, result, offsets, has_distance);

  for (c = 0; c < 2; c++) {
    GstVideoRegionOfInterestMeta *roi;
    gdouble box[4];
    guint x, y, w, h;

    if (!result->cameras[c].motion || offsets[c] < 0)
      continue;
    box_of_motion (box_of (result, o, c), box);
    x = (guint) floor (box[0]) + offsets[c];
    y = (guint) floor (box[1]);
    w = (guint) ceil (box[2]) - (guint) floor (box[0]);
    h = (guint) ceil (box[3]) - (guint) floor (box[1]);
    roi = gst_buffer_add_video_region_of_interest_meta (outbuf,
        c == 0 ? "reldisp-left" : "reldisp-right", x, y, w, h);
    if (roi && o)
      gst_video_region_of_interest_meta_add_param (roi,
          gst_structure_new ("reldisp", "valid", G_TYPE_BOOLEAN, o->valid,
              "disparity", G_TYPE_DOUBLE, o->disparity, NULL));
  }

  custom = gst_buffer_add_custom_meta (outbuf, GST_RELDISP_CUSTOM_META_NAME);
  if (custom) {
    GstStructure *s = gst_custom_meta_get_structure (custom);

    gst_structure_set_name (s, "reldisp");
    gst_structure_foreach (mirror, copy_field, s);
  }
}

/* The metas on the output buffer, and the message to post for this frame
 * (NULL for none): the frame's own, or a summary at the end of an
 * interval. */
GstStructure *
gst_reldisp_report (GstRelDisp * self, GstBuffer * outbuf,
    const GstRelDispSettings * settings, const ReldispResult * result,
    const GstRelDispTimes * times, gboolean has_distance)
{
  GstRelDispSummary *sum = &self->state.summary;
  GstStructure *structure, *message = NULL;
  GstClockTime elapsed;
  gint offsets[2];

  if (!self->state.alignment_warned &&
      gst_reldisp_vertical_offset_to_set (result, &settings->params)) {
    const ReldispAlignment *alignment = &result->alignment;

    /* Once per run: objects stay refused until it is set. */
    self->state.alignment_warned = TRUE;
    GST_ELEMENT_WARNING (self, STREAM, FAILED,
        ("The cameras are not level: the left picture lies %.1f px lower "
            "than the right one, more than vertical-tolerance (%.1f px) "
            "allows, so no object is measured. Set vertical-offset=%.1f, "
            "leave estimate-vertical-offset on, or straighten the cameras.",
            alignment->vertical_offset,
            settings->params.vertical_tolerance,
            alignment->vertical_offset),
        ("vertical-offset-estimate %.2f px from %u samples, vertical-offset "
            "%.2f", alignment->vertical_offset,
            alignment->vertical_offset_samples,
            settings->params.vertical_offset));
  }
  gst_reldisp_view_offsets (settings->output, result->width, offsets);
  structure = gst_reldisp_structure_of_result (result, times, has_distance);
  gst_reldisp_attach_metas (outbuf, result, offsets, has_distance, structure);

  if (settings->message_interval == 0) {
    if (settings->post_messages)
      return structure;
    gst_structure_free (structure);
    return NULL;
  }
  gst_structure_free (structure);

  gst_reldisp_summary_add (sum, result, times);
  if (!GST_CLOCK_TIME_IS_VALID (times->running_time) ||
      !GST_CLOCK_TIME_IS_VALID (sum->first_running_time))
    return NULL;
  elapsed = times->running_time - sum->first_running_time +
      (GST_CLOCK_TIME_IS_VALID (times->duration) ? times->duration : 0);
  if (elapsed < settings->message_interval)
    return NULL;
  if (settings->post_messages) {
    GstSegment *segment = &GST_AGGREGATOR_PAD (GST_AGGREGATOR_SRC_PAD
        (self))->segment;

    message = gst_reldisp_structure_of_summary (sum, &settings->params,
        gst_segment_to_stream_time (segment, GST_FORMAT_TIME, sum->first_pts));
  }
  gst_reldisp_summary_reset (sum);
  return message;
}
