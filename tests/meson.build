test_env = environment()
test_env.set('G_DEBUG', 'gc-friendly')
test_env.set('MALLOC_CHECK_', '2')

subdir('core')
subdir('bench')
subdir('fuzz')

# Element tests are isolated: no system registry, a registry file per test,
# this build's plugin and a private folder that links only the system
# plugins the tests use (GStreamer's own, from gstreamer, -base and -good),
# so that whatever else is installed is never loaded into a test.
gst_system_plugins = gst_dep.get_variable(pkgconfig : 'pluginsdir')
test_plugins = ['coreelements', 'coretracers', 'app', 'videotestsrc',
  'videoconvertscale', 'videorate', 'videocrop', 'jpeg', 'avi', 'playback',
  'typefindfunctions', 'compositor', 'x264', 'libav', 'videofilter']
test_plugin_dir = meson.current_build_dir() / 'gst-plugins'
test_plugin_links = custom_target('test-plugin-links',
  output : 'gst-plugins.stamp',
  command : [find_program('link-plugins.sh'), test_plugin_dir,
    gst_system_plugins, '@OUTPUT@'] + test_plugins,
  build_by_default : true,
)
gst_test_env_vars = {
  'GST_PLUGIN_SYSTEM_PATH_1_0' : '',
  'GST_PLUGIN_PATH_1_0' : plugin_build_dir + ':' + test_plugin_dir,
  'RELDISP_TEST_PLUGINS' : ':'.join(['reldisp'] + test_plugins),
  'CK_DEFAULT_TIMEOUT' : '60',
  'GST_DEBUG' : '*:1',
}
# The element tests also check that nothing is leaked: with the leaks tracer
# gst-check shuts GStreamer down after each test and fails it on a leak.
gst_check_env_vars = gst_test_env_vars + {'GST_TRACERS' : 'leaks'}
subdir('check')

# The examples run headless, so that none of them rots.
python3 = find_program('/usr/bin/python3')
sh = find_program('sh')
examples_dir = meson.project_source_root() / 'examples'
example_tests = {
  'python-read-disparity' : [python3,
    [examples_dir / 'python/read-disparity.py', '--frames', '40', '--expect', '8']],
  'python-plot-distance' : [python3,
    [examples_dir / 'python/plot-distance.py', '--no-live', '--frames', '60',
     '--png', meson.current_build_dir() / 'plot-distance.png',
     '--csv', meson.current_build_dir() / 'plot-distance.csv']],
  'python-calibrate' : [python3,
    [examples_dir / 'python/calibrate.py', '--frames', '90', '--check']],
  'launch-scripts' : [sh,
    [meson.current_source_dir() / 'examples/launch-scripts.sh', examples_dir,
     meson.current_build_dir() / 'launch-scripts']],
}
if is_variable('print_distance')
  example_tests += {'c-print-distance' : [print_distance, []]}
endif
foreach name, spec : example_tests
  env = environment(gst_test_env_vars)
  env.set('GST_REGISTRY', meson.current_build_dir() / 'example-' + name + '.registry')
  env.set('MPLBACKEND', 'Agg')
  test('examples/' + name, spec[0],
    args : spec[1],
    env : env,
    timeout : 180,
    suite : 'examples',
    depends : [reldisp_plugin, test_plugin_links],
  )
endforeach

# Every example's options explain themselves in --help.
test('examples/help', python3,
  args : [meson.current_source_dir() / 'examples/check-help.py',
    examples_dir / 'python/plot-distance.py',
    examples_dir / 'python/calibrate.py',
    examples_dir / 'python/read-disparity.py',
    examples_dir / 'demo/reldisp_demo.py'],
  env : {'MPLBACKEND' : 'Agg'},
  suite : 'examples',
)

# Every case in the core and element test files is registered above.
test('registered-cases', python3,
  args : [meson.current_source_dir() / 'check-registered.py',
    meson.current_source_dir()],
  suite : 'core',
)

# The C example built against the build tree as the docs show, without
# installing anything.
uninstalled_env = environment(gst_test_env_vars)
uninstalled_env.set('GST_REGISTRY', meson.current_build_dir() / 'uninstalled.registry')
test('uninstalled', sh,
  args : [meson.current_source_dir() / 'install/check-uninstalled.sh',
    meson.project_build_root(), meson.project_source_root(),
    meson.current_build_dir() / 'uninstalled-check'],
  env : uninstalled_env,
  timeout : 300,
  suite : 'install',
  is_parallel : false,
  depends : [reldisp_plugin, reldisp_meta_lib, test_plugin_links],
)

# What `meson install` gives a user, checked in a temporary root.
test('install', sh,
  args : [meson.current_source_dir() / 'install/check-install.sh',
    meson.project_build_root(), meson.project_source_root(),
    meson.current_build_dir() / 'install-check', test_plugin_dir],
  timeout : 300,
  suite : 'install',
  depends : [reldisp_plugin, test_plugin_links],
  is_parallel : false,
)

# What webcams do to the pictures: codecs, unequal cameras, a barrel lens.
foreach case : ['mjpeg', 'mjpeg-still', 'mixed', 'h264', 'distortion']
  env = environment(gst_test_env_vars)
  env.set('GST_REGISTRY', meson.current_build_dir() / 'webcam-' + case + '.registry')
  test('e2e/webcam-' + case, python3,
    args : [meson.current_source_dir() / 'e2e/webcam.py', case],
    env : env,
    timeout : 600,
    # Long runs of code that the core and element suites also cover: kept
    # out of the sanitizer runs of suite e2e.
    suite : 'webcam',
    # The longest runs start first, so that none is left running alone at
    # the end of a parallel run.
    priority : 10,
    depends : [reldisp_plugin, test_plugin_links],
  )
endforeach

# Real camera footage (clips from Debian's opencv-doc, fetched by
# tests/fetch-footage.sh) cropped into stereo pairs with known shifts.
footage_dir = meson.project_build_root() / 'footage'
footage_cases = [['vtest', '8'], ['vtest', '16'], ['vtest', '32'],
  ['vtest', '48'], ['vtest', '64'], ['tree', '8'], ['tree', '16'],
  ['tree', '32'], ['vtest-paper', '16'], ['vtest-paper', '48'],
  # Views that differ as two webcams' do, at the shifts where each once
  # read a pair off by more than 5 px.
  ['vtest-mjpeg', '64'], ['vtest-exposure', '64'],
  ['vtest-misaligned', '8'], ['vtest-misaligned', '32'],
  ['vtest-locked', '32'], ['vtest-webcams', '8'], ['vtest-webcams', '48']]
foreach case : footage_cases
  env = environment(gst_test_env_vars)
  env.set('GST_REGISTRY', meson.current_build_dir() / 'footage-' + case[0] + '-' + case[1] + '.registry')
  env.set('RELDISP_FOOTAGE_DIR', footage_dir)
  test('e2e/footage-' + case[0] + '-' + case[1], python3,
    args : [meson.current_source_dir() / 'e2e/footage.py', case[0], case[1]],
    env : env,
    timeout : 300,
    # Like the webcam suite: long runs, kept out of the sanitizer runs.
    suite : 'footage',
    depends : [reldisp_plugin, test_plugin_links],
  )
endforeach

foreach scenario : ['stand', 'walk', 'rotate', 'flicker']
  env = environment(gst_test_env_vars)
  env.set('GST_REGISTRY', meson.current_build_dir() / 'e2e-' + scenario + '.registry')
  test('e2e/' + scenario, python3,
    args : [meson.current_source_dir() / 'e2e/scenarios.py', scenario],
    env : env,
    timeout : 300,
    suite : 'e2e',
    depends : [reldisp_plugin, test_plugin_links],
  )
endforeach
