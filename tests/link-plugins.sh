#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Makes the tests' private plugin folder: links to the few system GStreamer
# plugins the tests use, so that no other installed plugin is loaded into a
# test (with its own leaks and crashes).
#   link-plugins.sh OUT_DIR SYSTEM_PLUGIN_DIR STAMP NAME...
set -eu
out=$1
system=$2
stamp=$3
shift 3
rm -rf "$out"
mkdir -p "$out"
for name in "$@"; do
  file="$system/libgst$name.so"
  if [ -e "$file" ]; then
    ln -s "$file" "$out/libgst$name.so"
  else
    echo "link-plugins: $file is not installed; tests that use it will fail" >&2
  fi
done
echo "$*" > "$stamp"
