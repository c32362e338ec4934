/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * reldisp's analysis of a stereo frame: the core run on both cameras' new
 * frames, with each camera's own exposure time, and its errors named.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <string.h>

#include "gstreldisp-private.h"

GST_DEBUG_CATEGORY_EXTERN (gst_reldisp_debug);
#define GST_CAT_DEFAULT gst_reldisp_debug

/* Called with the analyzer lock held; on failure it names the reason. */
GstFlowReturn
gst_reldisp_check_analyzer_status (GstRelDisp * self, ReldispStatus status,
    const gchar * call)
{
  gchar *why;

  if (status == RELDISP_OK)
    return GST_FLOW_OK;
  why = g_strdup (reldisp_analyzer_last_error (self->state.analyzer));
  if (status == RELDISP_ERROR_INVALID_PARAMS)
    /* The property ranges keep most of this from happening; the rest
     * (min-disparity above max-disparity) is named here. */
    GST_ELEMENT_ERROR (self, LIBRARY, SETTINGS,
        ("Invalid reldisp settings: %s", why),
        ("%s() returned %s", call, reldisp_status_to_string (status)));
  else
    GST_ELEMENT_ERROR (self, STREAM, FAILED,
        ("Could not analyse the stereo frame: %s", why),
        ("%s() returned %s", call, reldisp_status_to_string (status)));
  g_free (why);
  return GST_FLOW_ERROR;
}

/* Runs the core on the stereo frame; the fresh frames become the kept
 * ones whatever the outcome. */
GstFlowReturn
gst_reldisp_analyse (GstRelDisp * self, const GstRelDispSettings * settings,
    GstRelDispInputs * in, const GstRelDispTimes * times,
    ReldispResult * result)
{
  GstRelDispState *state = &self->state;
  gboolean masks = settings->output == GST_RELDISP_OUTPUT_MOTION &&
      in->width > 0;
  ReldispCameraFrame cameras[2];
  ReldispStatus status;
  GstFlowReturn ret;
  gint c;

  if (masks && (ret = gst_reldisp_ensure_masks (self, in->width, in->height)))
    return ret;

  g_mutex_lock (&self->analyzer_lock);
  if (!state->analyzer) {
    g_mutex_unlock (&self->analyzer_lock);
    return GST_FLOW_FLUSHING;
  }
  for (c = 0; c < 2; c++) {
    cameras[c].plane = in->fresh[c];
    cameras[c].exposure_ns = in->exposures[c];
    cameras[c].mask = masks ? state->mask[c] : NULL;
    cameras[c].mask_stride = in->width;
  }
  status = reldisp_analyzer_process_cameras (state->analyzer, &cameras[0],
      &cameras[1], GST_CLOCK_TIME_IS_VALID (times->running_time) ?
      (gint64) times->running_time : -1, result);
  gst_reldisp_keep_inputs (state, in);
  ret = gst_reldisp_check_analyzer_status (self, status,
      "reldisp_analyzer_process_cameras");
  g_mutex_unlock (&self->analyzer_lock);
  if (ret != GST_FLOW_OK)
    return ret;

  GST_LOG_OBJECT (self, "output %" GST_TIME_FORMAT ": left %s, right %s, "
      "%s, %u objects, nearest %s", GST_TIME_ARGS (times->timestamp),
      in->fresh[0] ? "new" : "repeat", in->fresh[1] ? "new" : "repeat",
      reldisp_frame_state_to_string (result->state), result->n_objects,
      result->n_objects && result->objects[0].valid ? "valid" : "not valid");
  /* Frames the core took are the reference now; a stale stereo frame takes
   * neither. */
  if (result->state != RELDISP_FRAME_STALE) {
    for (c = 0; c < 2; c++) {
      state->last_buffer[c] = in->buffers[c];
      state->last_pts[c] = in->buffers[c] ? GST_BUFFER_PTS (in->buffers[c]) :
          GST_CLOCK_TIME_NONE;
    }
  }
  /* Neither camera had a frame: the core kept its own idea of the size. */
  result->width = in->width;
  result->height = in->height;
  if (masks && !in->fresh[0] && !in->fresh[1]) {
    memset (state->mask[0], 0, (gsize) in->width * in->height);
    memset (state->mask[1], 0, (gsize) in->width * in->height);
  }
  return GST_FLOW_OK;
}
