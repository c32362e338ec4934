#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Runs the launch-line examples headless on reldisptestsrc and checks that
# each one measured something.
#   launch-scripts.sh EXAMPLES_DIR WORK_DIR
set -eu
examples=$1
work=$2
mkdir -p "$work"
export GST_LAUNCH_FLAGS=-m
failed=0

valid_count() {
  grep -c 'reldisp, .*valid=(boolean)true' "$1" || true
}

check() {
  name=$1
  log=$2
  n=$(valid_count "$log")
  if [ "$n" -ge "$3" ]; then
    echo "ok: $name: $n valid measurements"
  else
    echo "FAILED: $name: $n valid measurements (wanted >= $3)"
    tail -n 20 "$log"
    failed=1
  fi
}

SRC_LEFT="reldisptestsrc view=left num-buffers=30" \
SRC_RIGHT="reldisptestsrc view=right num-buffers=30" \
SINK=fakesink "$examples/launch/two-webcams.sh" > "$work/two-webcams.log" 2>&1
check two-webcams "$work/two-webcams.log" 25

# A side-by-side stereo camera, made of the two synthetic views.
SRC="reldisptestsrc view=left num-buffers=30 ! c.sink_0 \
  reldisptestsrc view=right num-buffers=30 ! c.sink_1 \
  compositor name=c sink_1::xpos=640 ! video/x-raw,width=1280,height=480" \
SINK=fakesink WIDTH=1280 HEIGHT=480 BASELINE=0.08 HFOV=60 \
  "$examples/launch/side-by-side-camera.sh" > "$work/side-by-side.log" 2>&1
check side-by-side-camera "$work/side-by-side.log" 25

# Two recorded files.
for view in left right; do
  gst-launch-1.0 -q reldisptestsrc view=$view num-buffers=30 ! \
    video/x-raw,width=320,height=240 ! jpegenc quality=95 ! avimux ! \
    filesink location="$work/$view.avi"
done
LEFT_FILE="$work/left.avi" RIGHT_FILE="$work/right.avi" OUT="$work/annotated.avi" \
  "$examples/launch/record-files.sh" > "$work/record.log" 2>&1
cat "$work/record.log"
check record-files "$work/annotated.avi.messages.txt" 20
if [ ! -s "$work/annotated.avi" ]; then
  echo "FAILED: record-files wrote no video"
  failed=1
fi
exit $failed
