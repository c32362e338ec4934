gst_dep = dependency('gstreamer-1.0', version : gst_req)
gst_base_dep = dependency('gstreamer-base-1.0', version : gst_req)
gst_video_dep = dependency('gstreamer-video-1.0', version : gst_req)

plugin_cdata = configuration_data()
plugin_cdata.set_quoted('VERSION', meson.project_version())
plugin_cdata.set_quoted('PACKAGE', meson.project_name())
plugin_cdata.set_quoted('PACKAGE_ORIGIN', 'gst-reldisp')
configure_file(output : 'config.h', configuration : plugin_cdata)

plugin_c_args = ['-DHAVE_CONFIG_H']
plugin_incdirs = include_directories('.')

# The public meta library: <gst/reldisp/reldisp.h>, gstreamer-reldisp-1.0.
reldisp_meta_lib = shared_library('gstreldisp-' + api_version,
  files('reldisp/gstreldispmeta.c'),
  c_args : plugin_c_args + ['-DBUILDING_GST_RELDISP'],
  include_directories : plugin_incdirs,
  gnu_symbol_visibility : 'hidden',
  version : lib_version,
  soversion : lib_soversion,
  dependencies : [gst_dep, gst_video_dep],
  install : true,
)
install_headers('reldisp/reldisp.h', subdir : 'gstreamer-' + api_version / 'gst' / 'reldisp')

reldisp_meta_dep = declare_dependency(
  link_with : reldisp_meta_lib,
  include_directories : top_incdir,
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

reldisp_plugin = shared_module('gstreldisp',
  files(
    'plugin.c',
    'reldisp/gstreldisp.c',
    'reldisptestsrc/gstreldisptestsrc.c',
  ),
  c_args : plugin_c_args,
  include_directories : plugin_incdirs,
  gnu_symbol_visibility : 'hidden',
  dependencies : [gst_dep, gst_base_dep, gst_video_dep, reldisp_meta_dep,
    reldisp_core_dep, libm_dep],
  install : true,
  install_dir : plugins_install_dir,
)

plugin_build_dir = meson.current_build_dir()
devenv = environment()
devenv.prepend('GST_PLUGIN_PATH', plugin_build_dir)
meson.add_devenv(devenv)
