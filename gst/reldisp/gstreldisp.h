/* SPDX-License-Identifier: LGPL-2.1-or-later */

#ifndef __GST_RELDISP_ELEMENT_H__
#define __GST_RELDISP_ELEMENT_H__

#include <gst/gst.h>
#include <gst/video/video.h>

G_BEGIN_DECLS

/**
 * GstRelDispOutput:
 * @GST_RELDISP_OUTPUT_SIDE_BY_SIDE: both views, left then right
 * @GST_RELDISP_OUTPUT_LEFT: the left view only
 * @GST_RELDISP_OUTPUT_RIGHT: the right view only
 * @GST_RELDISP_OUTPUT_MOTION: the two motion masks side by side
 *
 * What the reldisp element outputs.
 */
typedef enum
{
  GST_RELDISP_OUTPUT_SIDE_BY_SIDE,
  GST_RELDISP_OUTPUT_LEFT,
  GST_RELDISP_OUTPUT_RIGHT,
  GST_RELDISP_OUTPUT_MOTION,
} GstRelDispOutput;

#define GST_TYPE_RELDISP_OUTPUT (gst_reldisp_output_get_type ())
GType gst_reldisp_output_get_type (void);

#define GST_TYPE_RELDISP (gst_reldisp_get_type ())
G_DECLARE_FINAL_TYPE (GstRelDisp, gst_reldisp, GST, RELDISP,
    GstVideoAggregator)

GST_ELEMENT_REGISTER_DECLARE (reldisp)

G_END_DECLS

#endif /* __GST_RELDISP_ELEMENT_H__ */
