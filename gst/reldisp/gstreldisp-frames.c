/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * reldisp's frames: reading each camera's luma for the core (in place where
 * the format has a Y plane), keeping the frames the core reads as the
 * previous ones, and composing the output picture from the converted views
 * or the motion masks.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <string.h>

#include "gstreldisp-private.h"

GST_DEBUG_CATEGORY_EXTERN (gst_reldisp_debug);
#define GST_CAT_DEFAULT gst_reldisp_debug

/* Only once the core has forgotten the frames (reset or freed). */
void
gst_reldisp_release_kept_frames (GstRelDispState * state)
{
  gint c;

  for (c = 0; c < 2; c++) {
    if (state->kept_mapped[c])
      gst_video_frame_unmap (&state->kept[c]);
    state->kept_mapped[c] = FALSE;
  }
}

/* The frame just given to the core for camera becomes the kept one; the
 * one before it is let go. */
static void
keep_frame (GstRelDispState * state, gint camera, GstVideoFrame * frame)
{
  if (state->kept_mapped[camera])
    gst_video_frame_unmap (&state->kept[camera]);
  state->kept[camera] = *frame;
  state->kept_mapped[camera] = TRUE;
  state->luma_slot[camera] ^= 1;
}

void
gst_reldisp_free_state (GstRelDispState * state)
{
  gint c, slot;

  g_clear_pointer (&state->analyzer, reldisp_analyzer_free);
  gst_reldisp_release_kept_frames (state);
  for (c = 0; c < 2; c++) {
    for (slot = 0; slot < 2; slot++) {
      g_clear_pointer (&state->luma[c][slot], g_free);
      state->luma_size[c][slot] = 0;
    }
    g_clear_pointer (&state->mask[c], g_free);
    state->mask_size[c] = 0;
  }
}

gboolean
gst_reldisp_ensure_scratch (guint8 ** data, gsize * size, gsize needed)
{
  if (*size >= needed)
    return TRUE;
  g_free (*data);
  *data = g_try_malloc (needed);
  *size = *data ? needed : 0;
  return *data != NULL;
}

/* The luma plane of a mapped input frame: in place where the format has a
 * Y plane, otherwise extracted into scratch.  Returns FALSE when out of
 * memory. */
static gboolean
luma_of_frame (GstRelDispState * state, gint camera, GstVideoFrame * frame,
    ReldispPlane * plane)
{
  const GstVideoFormatInfo *finfo = frame->info.finfo;
  gint width = GST_VIDEO_FRAME_WIDTH (frame);
  gint height = GST_VIDEO_FRAME_HEIGHT (frame);
  gint pstride = GST_VIDEO_FRAME_COMP_PSTRIDE (frame, 0);
  gint x, y, slot;
  guint8 *dst;

  plane->width = width;
  plane->height = height;

  if (!GST_VIDEO_FORMAT_INFO_IS_RGB (finfo) && pstride == 1) {
    plane->data = GST_VIDEO_FRAME_COMP_DATA (frame, 0);
    plane->stride = GST_VIDEO_FRAME_COMP_STRIDE (frame, 0);
    return TRUE;
  }

  slot = state->luma_slot[camera];
  if (!gst_reldisp_ensure_scratch (&state->luma[camera][slot],
          &state->luma_size[camera][slot], (gsize) width * height))
    return FALSE;
  dst = state->luma[camera][slot];

  if (!GST_VIDEO_FORMAT_INFO_IS_RGB (finfo)) {
    /* Packed YUV (YUY2, UYVY): every pstride-th byte is Y. */
    const guint8 *src = GST_VIDEO_FRAME_COMP_DATA (frame, 0);
    gint stride = GST_VIDEO_FRAME_COMP_STRIDE (frame, 0);

    for (y = 0; y < height; y++) {
      const guint8 *s = src + (gsize) y * stride;
      guint8 *d = dst + (gsize) y * width;

      for (x = 0; x < width; x++)
        d[x] = s[x * pstride];
    }
  } else {
    const guint8 *r = GST_VIDEO_FRAME_COMP_DATA (frame, GST_VIDEO_COMP_R);
    const guint8 *g = GST_VIDEO_FRAME_COMP_DATA (frame, GST_VIDEO_COMP_G);
    const guint8 *b = GST_VIDEO_FRAME_COMP_DATA (frame, GST_VIDEO_COMP_B);
    gint stride = GST_VIDEO_FRAME_COMP_STRIDE (frame, 0);

    /* BT.601 luma weights in 8-bit fixed point. */
    for (y = 0; y < height; y++) {
      gsize row = (gsize) y * stride;
      guint8 *d = dst + (gsize) y * width;

      for (x = 0; x < width; x++) {
        gsize i = row + (gsize) x * pstride;

        d[x] = (77 * r[i] + 150 * g[i] + 29 * b[i] + 128) >> 8;
      }
    }
  }
  plane->data = dst;
  plane->stride = width;
  return TRUE;
}

static ReldispChannel
channel_of_component (const GstVideoFormatInfo * finfo, gint comp)
{
  if (GST_VIDEO_FORMAT_INFO_IS_RGB (finfo)) {
    static const ReldispChannel rgb[] = { RELDISP_CHANNEL_R, RELDISP_CHANNEL_G,
      RELDISP_CHANNEL_B, RELDISP_CHANNEL_A
    };
    return rgb[comp];
  } else {
    static const ReldispChannel yuv[] = { RELDISP_CHANNEL_Y, RELDISP_CHANNEL_U,
      RELDISP_CHANNEL_V, RELDISP_CHANNEL_A
    };
    return yuv[comp];
  }
}

/* Describes a mapped output frame plane by plane for the canvas.  In
 * packed 4:2:2 (YUY2, UYVY) a sample is the two pixels that share a U and a
 * V: both their Y bytes carry Y, so drawings there have a two-pixel grain
 * across. */
static void
canvas_of_frame (GstVideoFrame * frame, ReldispCanvas * canvas)
{
  const GstVideoFormatInfo *finfo = frame->info.finfo;
  guint n_components = GST_VIDEO_FORMAT_INFO_N_COMPONENTS (finfo);
  guint comp, p;

  memset (canvas, 0, sizeof (*canvas));
  canvas->width = GST_VIDEO_FRAME_WIDTH (frame);
  canvas->height = GST_VIDEO_FRAME_HEIGHT (frame);
  canvas->n_planes = GST_VIDEO_FRAME_N_PLANES (frame);
  for (p = 0; p < (guint) canvas->n_planes; p++) {
    canvas->planes[p].data = GST_VIDEO_FRAME_PLANE_DATA (frame, p);
    canvas->planes[p].stride = GST_VIDEO_FRAME_PLANE_STRIDE (frame, p);
  }
  /* A plane's sample is as large and as subsampled as its coarsest
   * component's. */
  for (comp = 0; comp < n_components; comp++) {
    ReldispCanvasPlane *plane =
        &canvas->planes[GST_VIDEO_FORMAT_INFO_PLANE (finfo, comp)];

    plane->sample_size = MAX (plane->sample_size,
        GST_VIDEO_FORMAT_INFO_PSTRIDE (finfo, comp));
    plane->shift_x = MAX (plane->shift_x,
        (gint) GST_VIDEO_FORMAT_INFO_W_SUB (finfo, comp));
    plane->shift_y = MAX (plane->shift_y,
        (gint) GST_VIDEO_FORMAT_INFO_H_SUB (finfo, comp));
  }
  /* A finer component repeats inside the sample. */
  for (comp = 0; comp < n_components; comp++) {
    ReldispCanvasPlane *plane =
        &canvas->planes[GST_VIDEO_FORMAT_INFO_PLANE (finfo, comp)];
    gint pstride = GST_VIDEO_FORMAT_INFO_PSTRIDE (finfo, comp);
    gint offset;

    for (offset = GST_VIDEO_FORMAT_INFO_POFFSET (finfo, comp);
        offset >= 0 && offset < plane->sample_size && offset < 4 &&
        pstride > 0; offset += pstride)
      plane->channels[offset] = channel_of_component (finfo, comp);
  }
}

/* Copies a view (a frame in the output format, the size of one camera) into
 * the output frame at column x_offset. */
static void
copy_view (GstVideoFrame * out, GstVideoFrame * view, gint x_offset)
{
  const GstVideoFormatInfo *finfo = out->info.finfo;
  guint p, comp;

  for (p = 0; p < GST_VIDEO_FRAME_N_PLANES (out); p++) {
    gint first = -1;
    gint pstride, rows, row_bytes, dst_x, out_row_bytes, y;
    const guint8 *src;
    guint8 *dst;
    gint src_stride, dst_stride;

    for (comp = 0; comp < GST_VIDEO_FORMAT_INFO_N_COMPONENTS (finfo); comp++) {
      if (GST_VIDEO_FORMAT_INFO_PLANE (finfo, comp) == p) {
        first = comp;
        break;
      }
    }
    if (first < 0)
      continue;
    pstride = GST_VIDEO_FORMAT_INFO_PSTRIDE (finfo, first);
    rows = MIN (GST_VIDEO_FRAME_COMP_HEIGHT (view, first),
        GST_VIDEO_FRAME_COMP_HEIGHT (out, first));
    row_bytes = GST_VIDEO_FRAME_COMP_WIDTH (view, first) * pstride;
    dst_x = GST_VIDEO_SUB_SCALE (GST_VIDEO_FORMAT_INFO_W_SUB (finfo, first),
        x_offset) * pstride;
    out_row_bytes = GST_VIDEO_FRAME_COMP_WIDTH (out, first) * pstride;
    row_bytes = MIN (row_bytes, out_row_bytes - dst_x);
    if (row_bytes <= 0)
      continue;

    src = GST_VIDEO_FRAME_PLANE_DATA (view, p);
    dst = GST_VIDEO_FRAME_PLANE_DATA (out, p);
    src_stride = GST_VIDEO_FRAME_PLANE_STRIDE (view, p);
    dst_stride = GST_VIDEO_FRAME_PLANE_STRIDE (out, p);
    for (y = 0; y < rows; y++)
      memcpy (dst + (gsize) y * dst_stride + dst_x,
          src + (gsize) y * src_stride, row_bytes);
  }
}

/* Where each camera's view sits in the output picture; -1 when absent. */
void
gst_reldisp_view_offsets (GstRelDispOutput output, gint width, gint offsets[2])
{
  switch (output) {
    case GST_RELDISP_OUTPUT_LEFT:
      offsets[0] = 0;
      offsets[1] = -1;
      break;
    case GST_RELDISP_OUTPUT_RIGHT:
      offsets[0] = -1;
      offsets[1] = 0;
      break;
    case GST_RELDISP_OUTPUT_SIDE_BY_SIDE:
    case GST_RELDISP_OUTPUT_MOTION:
    default:
      offsets[0] = 0;
      offsets[1] = width;
      break;
  }
}


static const gchar *
camera_name (gint camera)
{
  return camera == RELDISP_CAMERA_LEFT ? "left" : "right";
}

/* Maps each camera's new frame and reads its luma into in->planes.  A
 * camera whose buffer is the one analysed last time (the aggregator repeats
 * it for a slower camera) has no fresh plane.  When both cameras changed
 * size and only one frame at the new size is here, nothing is read: that
 * stereo frame is stale. */
GstFlowReturn
gst_reldisp_read_inputs (GstRelDisp * self, GstRelDispInputs * in)
{
  GstRelDispState *state = &self->state;
  gint widths[2], heights[2];
  gint negotiated_widths[2] = { 0, 0 }, negotiated_heights[2] = { 0, 0 };
  gboolean sizes_in_transition = FALSE;
  gint c;

  memset (in, 0, sizeof (*in));
  if (gst_reldisp_get_input_sizes (self, widths, heights) &&
      (widths[0] != widths[1] || heights[0] != heights[1])) {
    if (gst_reldisp_get_negotiated_sizes (self, negotiated_widths,
            negotiated_heights) &&
        (negotiated_widths[0] != negotiated_widths[1] ||
            negotiated_heights[0] != negotiated_heights[1])) {
      gst_reldisp_post_size_mismatch (self, "aggregate_frames",
          negotiated_widths, negotiated_heights);
      return GST_FLOW_NOT_NEGOTIATED;
    }
    sizes_in_transition = TRUE;
  }

  for (c = 0; c < 2; c++) {
    GstVideoAggregatorPad *pad = self->pads[c];
    GstBuffer *buffer = gst_video_aggregator_pad_get_current_buffer (pad);
    GstVideoFrame *prepared = gst_video_aggregator_pad_get_prepared_frame (pad);
    GstClockTime exposure;

    in->buffers[c] = buffer;
    in->exposures[c] = -1;
    if (prepared && prepared->buffer)
      in->views[c] = prepared;
    if (!buffer || gst_buffer_get_size (buffer) == 0)
      continue;
    if (sizes_in_transition) {
      /* The camera still at the old size is shown as missing. */
      if (widths[c] != negotiated_widths[c] ||
          heights[c] != negotiated_heights[c])
        in->views[c] = NULL;
      continue;
    }
    if (buffer == state->last_buffer[c] &&
        GST_BUFFER_PTS (buffer) == state->last_pts[c])
      continue;
    if (!gst_video_frame_map (&in->frames[c], &pad->info, buffer, GST_MAP_READ)) {
      GST_ELEMENT_ERROR (self, STREAM, FAILED,
          ("Could not read the %s camera's frame", camera_name (c)),
          ("gst_video_frame_map() failed on %s for the buffer at %"
              GST_TIME_FORMAT, GST_PAD_NAME (pad),
              GST_TIME_ARGS (GST_BUFFER_PTS (buffer))));
      return GST_FLOW_ERROR;
    }
    in->mapped[c] = TRUE;
    if (!luma_of_frame (state, c, &in->frames[c], &in->planes[c])) {
      GST_ELEMENT_ERROR (self, RESOURCE, NO_SPACE_LEFT,
          ("Out of memory reading the %s camera's frame", camera_name (c)),
          ("g_try_malloc() of %dx%d bytes failed",
              GST_VIDEO_FRAME_WIDTH (&in->frames[c]),
              GST_VIDEO_FRAME_HEIGHT (&in->frames[c])));
      return GST_FLOW_ERROR;
    }
    in->fresh[c] = &in->planes[c];
    /* v4l2src stamps each buffer with its capture time: the cameras' own
     * instants, which free-running cameras need. */
    exposure = gst_segment_to_running_time (&GST_AGGREGATOR_PAD (pad)->segment,
        GST_FORMAT_TIME, GST_BUFFER_PTS (buffer));
    in->exposures[c] = GST_CLOCK_TIME_IS_VALID (exposure) ?
        (gint64) exposure : -1;
    in->width = in->planes[c].width;
    in->height = in->planes[c].height;
  }
  if (sizes_in_transition) {
    in->width = negotiated_widths[0];
    in->height = negotiated_heights[0];
  } else if (in->width == 0) {
    in->width = widths[0] > 0 ? widths[0] : widths[1];
    in->height = heights[0] > 0 ? heights[0] : heights[1];
  }
  return GST_FLOW_OK;
}

void
gst_reldisp_unmap_inputs (GstRelDispInputs * in)
{
  gint c;

  for (c = 0; c < 2; c++) {
    if (in->mapped[c])
      gst_video_frame_unmap (&in->frames[c]);
    in->mapped[c] = FALSE;
  }
}

/* The motion masks for output=motion, width x height each. */
GstFlowReturn
gst_reldisp_ensure_masks (GstRelDisp * self, gint width, gint height)
{
  GstRelDispState *state = &self->state;
  gint c;

  for (c = 0; c < 2; c++) {
    if (!gst_reldisp_ensure_scratch (&state->mask[c], &state->mask_size[c],
            (gsize) width * height)) {
      GST_ELEMENT_ERROR (self, RESOURCE, NO_SPACE_LEFT,
          ("Out of memory for the motion masks"),
          ("g_try_malloc() of %dx%d bytes failed", width, height));
      return GST_FLOW_ERROR;
    }
  }
  return GST_FLOW_OK;
}

/* After the core was given the fresh frames, whatever the outcome: it may
 * now read them until each camera's next frame. */
void
gst_reldisp_keep_inputs (GstRelDispState * state, GstRelDispInputs * in)
{
  gint c;

  for (c = 0; c < 2; c++) {
    if (in->fresh[c] && in->mapped[c]) {
      keep_frame (state, c, &in->frames[c]);
      in->mapped[c] = FALSE;
    }
  }
}

/* The output picture: each camera's view (or its motion mask) where the
 * output mode puts it, annotated when asked. */
GstFlowReturn
gst_reldisp_compose (GstRelDisp * self, GstBuffer * outbuf,
    const GstRelDispSettings * settings, const GstRelDispInputs * in,
    const ReldispResult * result, gboolean has_distance)
{
  GstVideoAggregator *vagg = GST_VIDEO_AGGREGATOR (self);
  GstRelDispState *state = &self->state;
  gboolean motion = settings->output == GST_RELDISP_OUTPUT_MOTION;
  GstVideoFrame out_frame;
  ReldispCanvas canvas;
  gint offsets[2];
  gint width = in->width, height = in->height, c;

  if (!gst_video_frame_map (&out_frame, &vagg->info, outbuf, GST_MAP_WRITE)) {
    GST_ELEMENT_ERROR (self, STREAM, FAILED,
        ("Could not write the output frame"),
        ("gst_video_frame_map() failed on the output buffer at %"
            GST_TIME_FORMAT, GST_TIME_ARGS (GST_BUFFER_PTS (outbuf))));
    return GST_FLOW_ERROR;
  }
  canvas_of_frame (&out_frame, &canvas);
  gst_reldisp_view_offsets (settings->output, width, offsets);
  for (c = 0; c < 2; c++) {
    if (offsets[c] < 0)
      continue;
    if (motion) {
      if (state->mask[c] && width > 0)
        reldisp_canvas_put_grey (&canvas, offsets[c], 0, state->mask[c],
            width, width, height);
    } else if (in->views[c]) {
      copy_view (&out_frame, in->views[c], offsets[c]);
    } else {
      /* No frame from this camera (not started, or at EOS): black. */
      reldisp_canvas_fill (&canvas, offsets[c], 0, width, height, 0x000000);
    }
  }
  if (settings->annotate) {
    for (c = 0; c < 2; c++) {
      if (offsets[c] >= 0)
        gst_reldisp_annotate_view (&canvas, result, &settings->params, c,
            offsets[c], has_distance);
    }
  }
  gst_video_frame_unmap (&out_frame);
  return GST_FLOW_OK;
}
