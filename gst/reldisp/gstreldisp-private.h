/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * What the reldisp element's files share: its settings and streaming state,
 * and the jobs it hands to gstreldisp-frames.c (reading cameras, composing
 * the picture), gstreldisp-report.c (messages and metas) and
 * gstreldisp-annotate.c (drawing).
 */

#ifndef __GST_RELDISP_PRIVATE_H__
#define __GST_RELDISP_PRIVATE_H__

#include <gst/video/video.h>

#include "gstreldisp.h"
#include "reldisp-canvas.h"
#include "reldisp-core.h"

G_BEGIN_DECLS
/* Property values; read and written under the object lock, copied once per
 * frame.  The core's parameters are kept as the core takes them, with the
 * core's defaults. */
    typedef struct
{
  ReldispParams params;
  GstRelDispOutput output;
  gboolean annotate;
  gboolean post_messages;
  guint64 message_interval;
} GstRelDispSettings;

/* Sums over a message interval. */
typedef struct
{
  guint frames;
  guint valid_frames;
  GstClockTime first_pts;
  GstClockTime first_running_time;
  GstClockTime end_pts;
  gdouble disparity_sum;
  guint leftmost_count;
  gdouble leftmost_sum;
  guint rightmost_count;
  gdouble rightmost_sum;
  guint offset_count;
  gdouble offset_sum;
  gdouble raw_disparity_sum;
  gdouble confidence_sum;
  gboolean have_box[2];
  gdouble box[2][4];
  gint width;
  guint brightness_changes;
} GstRelDispSummary;

/* Streaming state: touched only from the aggregator's streaming thread
 * (aggregate_frames, flush) and from start/stop when no streaming happens. */
typedef struct
{
  ReldispAnalyzer *analyzer;
  /* Identity of the last buffer analysed per camera; never dereferenced. */
  gconstpointer last_buffer[2];
  GstClockTime last_pts[2];
  /* The frame last given to the core per camera.  The core reads it in
   * place as the camera's previous frame (RELDISP_FRAMES_KEPT_BY_CALLER)
   * instead of copying every frame, so it stays mapped until the camera's
   * next frame has been given. */
  GstVideoFrame kept[2];
  gboolean kept_mapped[2];
  /* Luma extracted from packed and RGB formats: two buffers per camera,
   * the kept frame's and the next one's (luma_slot). */
  guint8 *luma[2][2];
  gsize luma_size[2][2];
  gint luma_slot[2];
  /* The motion masks. */
  guint8 *mask[2];
  gsize mask_size[2];
  GstRelDispSummary summary;
  /* The misalignment warning was posted for this run. */
  gboolean alignment_warned;
} GstRelDispState;

struct _GstRelDisp
{
  GstVideoAggregator parent;

  /* The two Always pads, owned by the element. */
  GstVideoAggregatorPad *pads[2];

  /* Protected by the object lock. */
  GstRelDispSettings settings;

  GstRelDispState state;
  /* Held while the analyzer is used, created or freed: the calibrate
   * signal reaches it from an application thread.  Never taken with the
   * object lock held. */
  GMutex analyzer_lock;
};

/* The times of an output frame, for messages. */
typedef struct
{
  GstClockTime timestamp;
  GstClockTime stream_time;
  GstClockTime running_time;
  GstClockTime duration;
} GstRelDispTimes;

/* One stereo frame's inputs as read for the core. */
typedef struct
{
  GstVideoFrame frames[2];
  gboolean mapped[2];
  ReldispPlane planes[2];
  /* The planes of the cameras with a new frame; NULL for a repeat. */
  const ReldispPlane *fresh[2];
  /* Each new frame's running time (its camera's exposure), -1 unknown. */
  gint64 exposures[2];
  /* The converted frames to show (NULL: none, drawn black). */
  GstVideoFrame *views[2];
  GstBuffer *buffers[2];
  gint width, height;
} GstRelDispInputs;

/* gstreldisp-caps.c: the negotiation vfuncs, and the cameras' sizes. */
gboolean gst_reldisp_get_input_sizes (GstRelDisp * self, gint widths[2],
    gint heights[2]);
gboolean gst_reldisp_get_negotiated_sizes (GstRelDisp * self, gint widths[2],
    gint heights[2]);
void gst_reldisp_post_size_mismatch (GstRelDisp * self, const gchar * where,
    gint widths[2], gint heights[2]);
GstCaps *gst_reldisp_update_caps (GstVideoAggregator * vagg, GstCaps * caps);
void gst_reldisp_find_best_format (GstVideoAggregator * vagg,
    GstCaps * downstream_caps, GstVideoInfo * best_info,
    gboolean * at_least_one_alpha);
gboolean gst_reldisp_sink_query (GstAggregator * agg, GstAggregatorPad * pad,
    GstQuery * query);
GstCaps *gst_reldisp_fixate_src_caps (GstAggregator * agg, GstCaps * caps);

/* gstreldisp-analysis.c */
GstFlowReturn gst_reldisp_check_analyzer_status (GstRelDisp * self,
    ReldispStatus status, const gchar * call);
GstFlowReturn gst_reldisp_analyse (GstRelDisp * self,
    const GstRelDispSettings * settings, GstRelDispInputs * in,
    const GstRelDispTimes * times, ReldispResult * result);

/* gstreldisp-frames.c */
gboolean gst_reldisp_ensure_scratch (guint8 ** data, gsize * size,
    gsize needed);
GstFlowReturn gst_reldisp_read_inputs (GstRelDisp * self,
    GstRelDispInputs * in);
void gst_reldisp_unmap_inputs (GstRelDispInputs * in);
GstFlowReturn gst_reldisp_ensure_masks (GstRelDisp * self, gint width,
    gint height);
void gst_reldisp_keep_inputs (GstRelDispState * state, GstRelDispInputs * in);
void gst_reldisp_release_kept_frames (GstRelDispState * state);
void gst_reldisp_free_state (GstRelDispState * state);
void gst_reldisp_view_offsets (GstRelDispOutput output, gint width,
    gint offsets[2]);
GstFlowReturn gst_reldisp_compose (GstRelDisp * self, GstBuffer * outbuf,
    const GstRelDispSettings * settings, const GstRelDispInputs * in,
    const ReldispResult * result, gboolean has_distance);

/* gstreldisp-report.c */
GstStructure *gst_reldisp_structure_of_result (const ReldispResult * result,
    const GstRelDispTimes * times, gboolean has_distance);
void gst_reldisp_summary_reset (GstRelDispSummary * sum);
void gst_reldisp_summary_add (GstRelDispSummary * sum,
    const ReldispResult * result, const GstRelDispTimes * times);
GstStructure *gst_reldisp_structure_of_summary (const GstRelDispSummary * sum,
    const ReldispParams * params, GstClockTime stream_time);
GstStructure *gst_reldisp_report (GstRelDisp * self, GstBuffer * outbuf,
    const GstRelDispSettings * settings, const ReldispResult * result,
    const GstRelDispTimes * times, gboolean has_distance);
void gst_reldisp_attach_metas (GstBuffer * outbuf,
    const ReldispResult * result, const gint offsets[2],
    gboolean has_distance, const GstStructure * mirror);

/* gstreldisp-annotate.c */
void gst_reldisp_annotate_view (const ReldispCanvas * canvas,
    const ReldispResult * result, const ReldispParams * params, gint camera,
    gint x_offset, gboolean has_distance);
gboolean gst_reldisp_vertical_offset_to_set (const ReldispResult * result,
    const ReldispParams * params);

G_END_DECLS
#endif /* __GST_RELDISP_PRIVATE_H__ */
