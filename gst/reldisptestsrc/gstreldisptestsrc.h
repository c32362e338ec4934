/* SPDX-License-Identifier: LGPL-2.1-or-later */

#ifndef __GST_RELDISP_TEST_SRC_H__
#define __GST_RELDISP_TEST_SRC_H__

#include <gst/gst.h>
#include <gst/base/gstpushsrc.h>

G_BEGIN_DECLS

#define GST_TYPE_RELDISP_TEST_SRC (gst_reldisp_test_src_get_type ())
G_DECLARE_FINAL_TYPE (GstRelDispTestSrc, gst_reldisp_test_src, GST,
    RELDISP_TEST_SRC, GstPushSrc)

#define GST_TYPE_RELDISP_TEST_SRC_VIEW (gst_reldisp_test_src_view_get_type ())
GType gst_reldisp_test_src_view_get_type (void);

#define GST_TYPE_RELDISP_TEST_SRC_SCENARIO \
  (gst_reldisp_test_src_scenario_get_type ())
GType gst_reldisp_test_src_scenario_get_type (void);

/* The name of the GstCustomMeta with the ground truth of each buffer. */
#define GST_RELDISP_TRUTH_META_NAME "GstRelDispTruthMeta"

GST_ELEMENT_REGISTER_DECLARE (reldisptestsrc)

G_END_DECLS

#endif /* __GST_RELDISP_TEST_SRC_H__ */
