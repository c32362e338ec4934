# The public meta library: <gst/reldisp/reldisp.h>, gstreamer-reldisp-1.0,
# laid out as GStreamer lays out its own libraries, so that the header is
# found by the same name in the source tree, the build tree's pkg-config
# file and an installed prefix.
reldisp_meta_lib = shared_library('gstreldisp-' + api_version,
  files('gstreldispmeta.c'),
  c_args : ['-DBUILDING_GST_RELDISP'],
  include_directories : gst_libs_incdir,
  gnu_symbol_visibility : 'hidden',
  version : lib_version,
  soversion : lib_soversion,
  dependencies : [gst_dep, gst_video_dep],
  install : true,
)
install_headers('reldisp.h', subdir : 'gstreamer-' + api_version / 'gst' / 'reldisp')

reldisp_meta_dep = declare_dependency(
  link_with : reldisp_meta_lib,
  include_directories : gst_libs_incdir,
  dependencies : [gst_dep, gst_video_dep],
)
meson.override_dependency('gstreamer-reldisp-' + api_version, reldisp_meta_dep)

pkgconfig.generate(reldisp_meta_lib,
  name : 'gstreamer-reldisp-' + api_version,
  filebase : 'gstreamer-reldisp-' + api_version,
  description : 'GstRelDispMeta: relative disparity measured by the reldisp element',
  subdirs : 'gstreamer-' + api_version,
  requires : ['gstreamer-1.0', 'gstreamer-video-1.0'],
)
