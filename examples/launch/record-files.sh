#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Two recorded files (one per camera, same size and rate) into reldisp;
# records the annotated output and the measurements.
#
#   LEFT_FILE=left.avi RIGHT_FILE=right.avi OUT=annotated.avi ./record-files.sh
#
# Writes OUT (MJPEG in AVI) and OUT.messages.txt (one "reldisp" message per
# frame, as gst-launch-1.0 -m prints them).  For a CSV, see
# examples/python/plot-distance.py --left-file/--right-file.
set -eu
: "${LEFT_FILE:?set LEFT_FILE}" "${RIGHT_FILE:?set RIGHT_FILE}"
OUT=${OUT:-annotated.avi}
BASELINE=${BASELINE:-0.08}
HFOV=${HFOV:-60}

gst-launch-1.0 -e -m \
  filesrc location="$LEFT_FILE" ! decodebin ! videoconvert ! queue ! r.sink_left \
  filesrc location="$RIGHT_FILE" ! decodebin ! videoconvert ! queue ! r.sink_right \
  reldisp name=r baseline="$BASELINE" hfov="$HFOV" ! videoconvert ! \
  jpegenc ! avimux ! filesink location="$OUT" |
  grep -E 'element "r" \(element\): reldisp,' > "$OUT.messages.txt"
echo "wrote $OUT and $OUT.messages.txt ($(wc -l < "$OUT.messages.txt") measurements)"
