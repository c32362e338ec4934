
plugin_cdata = configuration_data()
plugin_cdata.set_quoted('VERSION', meson.project_version())
plugin_cdata.set_quoted('PACKAGE', meson.project_name())
plugin_cdata.set_quoted('PACKAGE_ORIGIN', get_option('package-origin'))
configure_file(output : 'config.h', configuration : plugin_cdata)

plugin_c_args = ['-DHAVE_CONFIG_H']
plugin_incdirs = include_directories('.')

reldisp_plugin = shared_module('gstreldisp',
  files(
    'plugin.c',
    'reldisp/gstreldisp.c',
    'reldisp/gstreldisp-analysis.c',
    'reldisp/gstreldisp-annotate.c',
    'reldisp/gstreldisp-caps.c',
    'reldisp/gstreldisp-frames.c',
    'reldisp/gstreldisp-report.c',
    'reldisptestsrc/gstreldisptestsrc.c',
  ),
  c_args : plugin_c_args,
  include_directories : plugin_incdirs,
  gnu_symbol_visibility : 'hidden',
  dependencies : [gst_dep, gst_base_dep, gst_video_dep, reldisp_meta_dep,
    reldisp_core_dep, libm_dep],
  install : true,
  install_dir : plugins_install_dir,
  # Found from the plugin folder wherever the prefix is (/usr/local, a
  # destdir), with no LD_LIBRARY_PATH.
  install_rpath : '$ORIGIN/..',
)

plugin_build_dir = meson.current_build_dir()
devenv = environment()
devenv.prepend('GST_PLUGIN_PATH', plugin_build_dir)
meson.add_devenv(devenv)
