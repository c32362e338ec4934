project('gst-reldisp', 'c', 'cpp',
  version : '0.1.0',
  license : 'LGPL-2.1-or-later',
  meson_version : '>= 1.0.0',
  default_options : [
    'warning_level=3',
    'c_std=gnu11',
    'cpp_std=c++17',
    'buildtype=debugoptimized',
  ])

cc = meson.get_compiler('c')
cxx = meson.get_compiler('cpp')

# Debian ships the opencv4 pkg-config module only with the libopencv-dev
# meta package, which pulls in every OpenCV module (Qt, VTK, GDAL, MPI).  The
# core needs core and imgproc alone, so fall back to those two libraries
# when the module is absent.
opencv_dep = dependency('opencv4', version : '>= 4.0', required : false)
if not opencv_dep.found()
  opencv_incdir = get_option('opencv_includedir')
  if not cxx.has_header('opencv2/core.hpp', args : ['-I' + opencv_incdir])
    error('OpenCV 4 not found: neither the opencv4 pkg-config module nor ' +
      'the headers in @0@ (install libopencv-core-dev and '.format(opencv_incdir) +
      'libopencv-imgproc-dev, or set -Dopencv_includedir)')
  endif
  opencv_dep = declare_dependency(
    compile_args : ['-I' + opencv_incdir],
    dependencies : [
      cxx.find_library('opencv_core'),
      cxx.find_library('opencv_imgproc'),
    ])
endif

glib_dep = dependency('glib-2.0', version : '>= 2.74')
libm_dep = cc.find_library('m', required : false)

gst_req = '>= 1.22.0'
api_version = '1.0'
lib_version = '0.1.0'
lib_soversion = '0'
plugins_install_dir = get_option('libdir') / 'gstreamer-' + api_version
pkgconfig = import('pkgconfig')

gst_dep = dependency('gstreamer-1.0', version : gst_req)
gst_base_dep = dependency('gstreamer-base-1.0', version : gst_req)
gst_video_dep = dependency('gstreamer-video-1.0', version : gst_req)
gst_libs_incdir = include_directories('gst-libs')

subdir('src')
subdir('gst-libs/gst/reldisp')
subdir('gst')
subdir('tests/common')
if get_option('examples').allowed()
  subdir('examples')
endif
if get_option('tests').allowed()
  subdir('tests')
endif
