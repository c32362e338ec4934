#!/usr/bin/env bash
# gst-reldisp: set up, build, and run the demo or the tests.
#
#   ./run.sh demo   the main job on its embedded synthetic footage
#                   (LEFT=/dev/video0 RIGHT=/dev/video2 ./run.sh demo: live)
#   ./run.sh test   build and run the test suite
#
# On Debian bookworm as root it installs what is missing with apt-get;
# otherwise it prints the apt-get line to run and stops.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
cd "$here"
build=${BUILD_DIR:-build}
case "$build" in /*) ;; *) build="$here/$build" ;; esac
out=${OUT_DIR:-out}

packages=(
  meson ninja-build pkg-config g++
  libglib2.0-dev libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev
  libopencv-core-dev libopencv-imgproc-dev
  gstreamer1.0-tools gstreamer1.0-plugins-base gstreamer1.0-plugins-good
  gstreamer1.0-plugins-ugly gstreamer1.0-libav
  python3 python3-gi python3-gst-1.0 python3-numpy python3-matplotlib
)

usage() {
  sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
}

ensure_packages() {
  local missing=()
  local p
  for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${db:Status-Abbrev}' "$p" 2>/dev/null | grep -q '^ii'; then
      missing+=("$p")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "Missing packages. Run this, then try again:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
    exit 1
  fi
  echo "Installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
}

configure_and_build() {
  if [ -f "$build/build.ninja" ]; then
    meson setup --reconfigure "$build" >/dev/null
  else
    meson setup "$build"
  fi
  meson compile -C "$build"
}

# Counts meson's own results from its JSON test log.
summarise_tests() {
  /usr/bin/python3 "$here/tests/summarise-testlog.py" "$build/meson-logs/testlog.json"
}

cmd=${1:-}
case "$cmd" in
  demo)
    ensure_packages
    configure_and_build
    # The plugin from this build, and Debian's Python (it has the GI modules).
    GST_PLUGIN_PATH="$build/gst${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}" \
      /usr/bin/python3 examples/demo/reldisp_demo.py --out "$out"
    ;;
  test)
    ensure_packages
    configure_and_build
    # Real camera clips for the footage tests, from Debian's archive.
    tests/fetch-footage.sh "$build/footage" || true
    status=0
    meson test -C "$build" --print-errorlogs --num-processes "$(nproc)" || status=$?
    summarise_tests
    exit $status
    ;;
  *)
    usage
    ;;
esac
