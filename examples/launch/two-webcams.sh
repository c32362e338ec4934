#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Two USB webcams into reldisp, side by side in a window.
#
#   LEFT=/dev/video0 RIGHT=/dev/video2 BASELINE=0.08 HFOV=60 ./two-webcams.sh
#   MJPEG=1 ./two-webcams.sh          both cameras send MJPEG (two on one
#                                     USB 2.0 bus must: docs/webcams.md)
#   MJPEG_RIGHT=1 ./two-webcams.sh    only the right one does
#
# Both cameras get the same explicit caps (size and rate): reldisp needs the
# same size on both pads, and equal rates keep every frame measurable.
# See docs/getting-started.md and docs/webcams.md for setting the cameras
# up.  SRC_LEFT,
# SRC_RIGHT and SINK replace the sources and the sink (the tests use
# reldisptestsrc and fakesink).
set -eu
LEFT=${LEFT:-/dev/video0}
RIGHT=${RIGHT:-/dev/video2}
CAPS=${CAPS:-video/x-raw,width=640,height=480,framerate=30/1}
BASELINE=${BASELINE:-0.08}
HFOV=${HFOV:-60}
JPEG_CAPS=${JPEG_CAPS:-image/jpeg,width=640,height=480,framerate=30/1}
MJPEG_LEFT=${MJPEG_LEFT:-${MJPEG:-0}}
MJPEG_RIGHT=${MJPEG_RIGHT:-${MJPEG:-0}}

# A camera as raw video, or as MJPEG decoded (reldisp copes with the
# codec's blocky noise by itself).
camera() {
  if [ "$2" = 1 ]; then
    echo "v4l2src device=$1 ! $JPEG_CAPS ! jpegdec ! videoconvert ! videoscale"
  else
    echo "v4l2src device=$1 ! videoconvert ! videoscale"
  fi
}
SRC_LEFT=${SRC_LEFT:-$(camera "$LEFT" "$MJPEG_LEFT")}
SRC_RIGHT=${SRC_RIGHT:-$(camera "$RIGHT" "$MJPEG_RIGHT")}
SINK=${SINK:-videoconvert ! autovideosink}

# shellcheck disable=SC2086 # the descriptions are word lists on purpose
exec gst-launch-1.0 ${GST_LAUNCH_FLAGS:-} \
  $SRC_LEFT ! $CAPS ! queue ! r.sink_left \
  $SRC_RIGHT ! $CAPS ! queue ! r.sink_right \
  reldisp name=r baseline="$BASELINE" hfov="$HFOV" ! $SINK
