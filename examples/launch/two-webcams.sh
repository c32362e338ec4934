#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Two USB webcams into reldisp, side by side in a window.
#
#   LEFT=/dev/video0 RIGHT=/dev/video2 BASELINE=0.08 HFOV=60 ./two-webcams.sh
#
# Both cameras get the same explicit caps (size and rate): reldisp needs the
# same size on both pads, and equal rates keep every frame measurable.
# See docs/getting-started.md for setting the cameras up.  SRC_LEFT,
# SRC_RIGHT and SINK replace the sources and the sink (the tests use
# reldisptestsrc and fakesink).
set -eu
LEFT=${LEFT:-/dev/video0}
RIGHT=${RIGHT:-/dev/video2}
CAPS=${CAPS:-video/x-raw,width=640,height=480,framerate=30/1}
BASELINE=${BASELINE:-0.08}
HFOV=${HFOV:-60}
SRC_LEFT=${SRC_LEFT:-v4l2src device=$LEFT ! videoconvert ! videoscale}
SRC_RIGHT=${SRC_RIGHT:-v4l2src device=$RIGHT ! videoconvert ! videoscale}
SINK=${SINK:-videoconvert ! autovideosink}

# shellcheck disable=SC2086 # the descriptions are word lists on purpose
exec gst-launch-1.0 ${GST_LAUNCH_FLAGS:-} \
  $SRC_LEFT ! $CAPS ! queue ! r.sink_left \
  $SRC_RIGHT ! $CAPS ! queue ! r.sink_right \
  reldisp name=r baseline="$BASELINE" hfov="$HFOV" ! $SINK
