#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# The documented C example built the way the docs show against the build
# tree, without installing: with the build tree's pkg-config files
# (PKG_CONFIG_PATH=BUILD/meson-uninstalled), and inside `meson devenv`.
#   check-uninstalled.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -eu
build=$1
source=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
failed=0

# shellcheck disable=SC2046
if PKG_CONFIG_PATH="$build/meson-uninstalled" cc \
     "$source/examples/c/print-distance.c" -o "$work/print-distance" \
     $(PKG_CONFIG_PATH="$build/meson-uninstalled" pkg-config --cflags --libs \
       gstreamer-1.0 gstreamer-reldisp-1.0) 2> "$work/cc.log"; then
  echo "ok: built print-distance with PKG_CONFIG_PATH=build/meson-uninstalled"
else
  echo "FAILED: print-distance does not build against the build tree"
  cat "$work/cc.log"
  failed=1
fi

if meson devenv -C "$build" sh -c \
     'cc "$1" -o "$2" $(pkg-config --cflags --libs gstreamer-1.0 gstreamer-reldisp-1.0)' \
     sh "$source/examples/c/print-distance.c" "$work/print-distance-devenv" \
     > "$work/devenv.log" 2>&1; then
  echo "ok: built print-distance inside meson devenv"
else
  echo "FAILED: print-distance does not build inside meson devenv"
  cat "$work/devenv.log"
  failed=1
fi

# Run inside meson devenv: the build tree's plugin and library are found.
if [ $failed -eq 0 ] &&
   meson devenv -C "$build" "$work/print-distance-devenv" > "$work/run.log" 2>&1 &&
   grep -q "distance" "$work/run.log"; then
  echo "ok: $(tail -n 1 "$work/run.log")"
else
  echo "FAILED: print-distance did not measure inside meson devenv"
  tail -n 20 "$work/run.log" 2>/dev/null || true
  failed=1
fi
exit $failed
