test_env = environment()
test_env.set('G_DEBUG', 'gc-friendly')
test_env.set('MALLOC_CHECK_', '2')

subdir('core')

# Element tests are isolated: no system registry, a registry file per test,
# only this build's plugin and GStreamer's own plugin folder (videotestsrc,
# videoconvert, ...).
gst_system_plugins = gst_dep.get_variable(pkgconfig : 'pluginsdir')
gst_test_env_vars = {
  'GST_PLUGIN_SYSTEM_PATH_1_0' : '',
  'GST_PLUGIN_PATH_1_0' : plugin_build_dir + ':' + gst_system_plugins,
  'CK_DEFAULT_TIMEOUT' : '60',
  'GST_DEBUG' : '*:1',
}
subdir('check')

# The examples run headless, so that none of them rots.
python3 = find_program('/usr/bin/python3')
if true
  env = environment(gst_test_env_vars)
  env.set('GST_REGISTRY', meson.current_build_dir() / 'python-read-disparity.registry')
  test('examples/python-read-disparity', python3,
    args : [meson.project_source_root() / 'examples/python/read-disparity.py',
      '--frames', '40', '--expect', '8'],
    env : env,
    timeout : 120,
    suite : 'examples',
    depends : [reldisp_plugin],
  )
endif

foreach scenario : ['stand', 'walk', 'rotate']
  env = environment(gst_test_env_vars)
  env.set('GST_REGISTRY', meson.current_build_dir() / 'e2e-' + scenario + '.registry')
  test('e2e/' + scenario, python3,
    args : [meson.current_source_dir() / 'e2e/scenarios.py', scenario],
    env : env,
    timeout : 300,
    suite : 'e2e',
    depends : [reldisp_plugin],
  )
endforeach
