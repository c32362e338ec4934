/* SPDX-License-Identifier: LGPL-2.1-or-later */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <gst/gst.h>

#include "reldisp/gstreldisp.h"
#include "reldisptestsrc/gstreldisptestsrc.h"

static gboolean
plugin_init (GstPlugin * plugin)
{
  gboolean ret = FALSE;

  ret |= GST_ELEMENT_REGISTER (reldisp, plugin);
  ret |= GST_ELEMENT_REGISTER (reldisptestsrc, plugin);

  return ret;
}

GST_PLUGIN_DEFINE (GST_VERSION_MAJOR, GST_VERSION_MINOR, reldisp,
    "Relative disparity from motion in two uncalibrated cameras",
    plugin_init, VERSION, "LGPL", PACKAGE, PACKAGE_ORIGIN)
