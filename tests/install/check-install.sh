#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Installs the build into a temporary root and checks what a user gets:
# the plugin, the meta library, its header and pkg-config file; an
# application built against the installed pkg-config file; a clean
# gst-inspect-1.0.
#   check-install.sh BUILD_DIR SOURCE_DIR WORK_DIR SYSTEM_PLUGIN_DIR
set -eu
build=$1
source=$2
work=$3
system_plugins=$4
root="$work/root"
rm -rf "$work"
mkdir -p "$work"

meson install -C "$build" --no-rebuild --destdir "$root" > "$work/install.log"
eval "$(/usr/bin/python3 - "$build" <<'PY'
import json, subprocess, sys
opts = json.loads(subprocess.check_output(
    ["meson", "introspect", "--buildoptions", sys.argv[1]]))
values = {o["name"]: o["value"] for o in opts}
print(f"prefix='{values['prefix']}' libdir='{values['libdir']}' "
      f"includedir='{values['includedir']}'")
PY
)"
case "$libdir" in /*) ;; *) libdir="$prefix/$libdir" ;; esac
case "$includedir" in /*) ;; *) includedir="$prefix/$includedir" ;; esac

failed=0
for f in "$libdir/gstreamer-1.0/libgstreldisp.so" \
         "$libdir/libgstreldisp-1.0.so" \
         "$includedir/gstreamer-1.0/gst/reldisp/reldisp.h" \
         "$libdir/pkgconfig/gstreamer-reldisp-1.0.pc"; do
  if [ -e "$root$f" ]; then echo "ok: installed $f"; else echo "FAILED: missing $f"; failed=1; fi
done

# The installed file says prefix=$prefix; it lives under $root here.
export PKG_CONFIG_PATH="$root$libdir/pkgconfig${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
flags="$(pkg-config --cflags --libs gstreamer-1.0) $(pkg-config \
  --define-variable=prefix="$root$prefix" --cflags --libs gstreamer-reldisp-1.0)"
# shellcheck disable=SC2086
cc "$source/examples/c/print-distance.c" -o "$work/print-distance" $flags
echo "ok: built print-distance against the installed gstreamer-reldisp-1.0"

# The plugin finds its library by itself (RUNPATH), wherever the prefix
# is: only the plugin path is set for gst-inspect-1.0.
export GST_PLUGIN_SYSTEM_PATH_1_0=
export GST_PLUGIN_PATH_1_0="$root$libdir/gstreamer-1.0:$system_plugins"
export GST_REGISTRY="$work/registry.bin"
for element in reldisp reldisptestsrc; do
  if env -u LD_LIBRARY_PATH gst-inspect-1.0 "$element" > "$work/inspect-$element.log" 2> "$work/inspect-$element.err" &&
     [ ! -s "$work/inspect-$element.err" ]; then
    echo "ok: gst-inspect-1.0 $element is clean, with no LD_LIBRARY_PATH"
  else
    echo "FAILED: gst-inspect-1.0 $element"; cat "$work/inspect-$element.err"; failed=1
  fi
done
# The origin is a URL, or GStreamer's own words for none given.
origin=$(sed -n 's/^ *Origin URL *//p' "$work/inspect-reldisp.log")
case "$origin" in
  *://*|"Unknown package origin") echo "ok: origin URL: $origin" ;;
  *) echo "FAILED: origin URL \"$origin\" is neither a URL nor 'Unknown package origin'"; failed=1 ;;
esac

# The application needs the library's folder (or its own RUNPATH).
export LD_LIBRARY_PATH="$root$libdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
"$work/print-distance" > "$work/print-distance.log"
tail -n 1 "$work/print-distance.log"
grep -q "distance" "$work/print-distance.log" || { echo "FAILED: no distance printed"; failed=1; }

/usr/bin/python3 - <<'PY' || failed=1
import sys
import gi
gi.require_version("Gst", "1.0")
from gi.repository import GObject, Gst
Gst.init(None)
bad = []
for name in ("reldisp", "reldisptestsrc"):
    element = Gst.ElementFactory.make(name)
    own = [p for p in element.list_properties() if p.owner_type.name.startswith("GstRelDisp")]
    if not own:
        bad.append(f"{name}: no properties of its own")
    for p in own:
        if not p.blurb or p.blurb == p.name or not p.nick:
            bad.append(f"{name}.{p.name}: no blurb")
        if hasattr(p, "minimum") and not p.minimum < p.maximum:
            bad.append(f"{name}.{p.name}: no range")
        if isinstance(p, GObject.ParamSpecEnum):
            for value in p.enum_class.__enum_values__.values():
                if not value.value_nick or not value.value_name:
                    bad.append(f"{name}.{p.name}: undocumented value")
    print(f"ok: {name}: {len(own)} properties with blurbs and ranges"
          if not bad else "", end="\n" if not bad else "")
if bad:
    print("FAILED: " + "; ".join(bad))
    sys.exit(1)
PY
exit $failed
