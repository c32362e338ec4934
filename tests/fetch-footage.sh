#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Fetches the real camera clips the footage tests use from Debian's archive:
# opencv-doc's examples/data/vtest.avi (people walking across a plaza,
# 768x576, 10 fps, MPEG-4) and tree.avi (a hand at a window seen by a
# webcam, 320x240, 15 fps, Cinepak), with the package's copyright file.
# The package is downloaded, not installed; the clips are taken out of it.
#   fetch-footage.sh OUT_DIR
set -eu
out=$1
clips="vtest.avi tree.avi"
missing=0
for clip in $clips; do
  [ -s "$out/$clip" ] || missing=1
done
[ "$missing" = 0 ] && exit 0

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# As root apt drops to its own user to download, which cannot write here.
sandbox=
[ "$(id -u)" = 0 ] && sandbox="-o APT::Sandbox::User=root"
download() {
  (cd "$tmp" && apt-get download -q $sandbox opencv-doc)
}
# Package lists that are missing or stale are refreshed once, as root.
if ! download && ! { [ "$(id -u)" = 0 ] && apt-get update -q && download; }; then
  echo "fetch-footage: could not download opencv-doc (apt-get update first?);" \
    "the footage tests will fail" >&2
  exit 1
fi
data=./usr/share/doc/opencv-doc/examples/data
dpkg-deb --fsys-tarfile "$tmp"/opencv-doc_*.deb |
  tar -x -C "$tmp" "$data/vtest.avi" "$data/tree.avi" \
    ./usr/share/doc/opencv-doc/copyright
mkdir -p "$out"
for clip in $clips; do
  cp "$tmp/$data/$clip" "$out/$clip"
done
cp "$tmp/usr/share/doc/opencv-doc/copyright" "$out/copyright"
echo "fetch-footage: $clips from opencv-doc into $out"
