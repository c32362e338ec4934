/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * A C application embedding reldisp: builds a pipeline, reads the
 * GstRelDispMeta of each output buffer in a pad probe and prints the
 * distance.
 *
 *   cc print-distance.c -o print-distance \
 *     $(pkg-config --cflags --libs gstreamer-1.0 gstreamer-reldisp-1.0)
 *   ./print-distance                 # synthetic cameras, 60 frames
 *   ./print-distance "v4l2src device=/dev/video0 ! videoconvert ! videoscale ! video/x-raw,width=640,height=480" \
 *                    "v4l2src device=/dev/video2 ! videoconvert ! videoscale ! video/x-raw,width=640,height=480"
 */

#include <stdio.h>

#include <gst/gst.h>
#include <gst/reldisp/reldisp.h>

static guint valid_frames;

static GstPadProbeReturn
on_buffer (GstPad * pad, GstPadProbeInfo * info, gpointer user_data)
{
  GstBuffer *buffer = GST_PAD_PROBE_INFO_BUFFER (info);
  GstRelDispMeta *meta = gst_buffer_get_reldisp_meta (buffer);

  (void) pad;
  (void) user_data;
  if (!meta) {
    g_printerr ("a buffer without GstRelDispMeta\n");
    return GST_PAD_PROBE_OK;
  }
  if (meta->valid) {
    valid_frames++;
    if (meta->has_distance)
      g_print ("%" GST_TIME_FORMAT "  disparity %6.2f px  distance %5.2f m\n",
          GST_TIME_ARGS (GST_BUFFER_PTS (buffer)), meta->disparity,
          meta->distance);
    else
      g_print ("%" GST_TIME_FORMAT "  disparity %6.2f px  relative %6.2f\n",
          GST_TIME_ARGS (GST_BUFFER_PTS (buffer)), meta->disparity,
          meta->relative_distance);
  } else {
    g_print ("%" GST_TIME_FORMAT "  nothing measured\n",
        GST_TIME_ARGS (GST_BUFFER_PTS (buffer)));
  }
  return GST_PAD_PROBE_OK;
}

int
main (int argc, char **argv)
{
  const gchar *left = "reldisptestsrc view=left num-buffers=60";
  const gchar *right = "reldisptestsrc view=right num-buffers=60";
  GError *error = NULL;
  GstElement *pipeline, *sink;
  GstPad *pad;
  GstBus *bus;
  GstMessage *msg;
  gchar *description;
  int status = 0;

  gst_init (&argc, &argv);
  if (argc == 3) {
    left = argv[1];
    right = argv[2];
  } else if (argc != 1) {
    g_printerr ("usage: %s [LEFT-SOURCE RIGHT-SOURCE]\n", argv[0]);
    return 2;
  }
  description = g_strdup_printf ("%s ! r.sink_left %s ! r.sink_right "
      "reldisp name=r baseline=0.08 hfov=60 output=left ! fakesink name=sink",
      left, right);
  pipeline = gst_parse_launch (description, &error);
  g_free (description);
  if (!pipeline) {
    g_printerr ("cannot build the pipeline: %s\n", error->message);
    g_error_free (error);
    return 1;
  }

  sink = gst_bin_get_by_name (GST_BIN (pipeline), "sink");
  pad = gst_element_get_static_pad (sink, "sink");
  gst_pad_add_probe (pad, GST_PAD_PROBE_TYPE_BUFFER, on_buffer, NULL, NULL);
  gst_object_unref (pad);
  gst_object_unref (sink);

  bus = gst_element_get_bus (pipeline);
  gst_element_set_state (pipeline, GST_STATE_PLAYING);
  msg = gst_bus_timed_pop_filtered (bus, GST_CLOCK_TIME_NONE,
      GST_MESSAGE_EOS | GST_MESSAGE_ERROR);
  if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR) {
    GError *err = NULL;
    gchar *debug = NULL;

    gst_message_parse_error (msg, &err, &debug);
    g_printerr ("error: %s\n%s\n", err->message, debug ? debug : "");
    g_clear_error (&err);
    g_free (debug);
    status = 1;
  }
  gst_message_unref (msg);
  gst_element_set_state (pipeline, GST_STATE_NULL);
  gst_object_unref (bus);
  gst_object_unref (pipeline);
  g_print ("%u frames with a distance\n", valid_frames);
  return status != 0 ? status : (valid_frames > 0 ? 0 : 1);
}
