#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# One stereo USB camera whose frames hold both views side by side (left
# half, right half): split with a tee and two videocrops into reldisp.
#
#   DEVICE=/dev/video0 WIDTH=1280 HEIGHT=480 BASELINE=0.06 HFOV=70 ./side-by-side-camera.sh
#
# WIDTH and HEIGHT are the camera's whole frame; each view is WIDTH/2 wide.
# SRC (a source of side-by-side frames) and SINK replace the camera and the
# window.
set -eu
DEVICE=${DEVICE:-/dev/video0}
WIDTH=${WIDTH:-1280}
HEIGHT=${HEIGHT:-480}
BASELINE=${BASELINE:-0.06}
HFOV=${HFOV:-70}
HALF=$((WIDTH / 2))
SRC=${SRC:-v4l2src device=$DEVICE ! video/x-raw,width=$WIDTH,height=$HEIGHT ! videoconvert}
SINK=${SINK:-videoconvert ! autovideosink}

# shellcheck disable=SC2086
exec gst-launch-1.0 ${GST_LAUNCH_FLAGS:-} \
  $SRC ! tee name=t \
  t. ! queue ! videocrop right=$HALF ! r.sink_left \
  t. ! queue ! videocrop left=$HALF ! r.sink_right \
  reldisp name=r baseline="$BASELINE" hfov="$HFOV" ! $SINK
