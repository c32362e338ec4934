bench_core = executable('bench-core',
  files('bench-core.cpp'),
  dependencies : [reldisp_core_dep, synthetic_dep, opencv_dep],
)
benchmark('core', bench_core, timeout : 600)

bench_scene = executable('bench-scene',
  files('bench-scene.cpp'),
  dependencies : [reldisp_core_dep],
)
benchmark('scene', bench_scene, timeout : 600)

gst_app_dep = dependency('gstreamer-app-1.0', version : gst_req)
bench_element = executable('bench-element',
  files('bench-element.c'),
  dependencies : [gst_dep, gst_app_dep],
)
benchmark('element', bench_element,
  args : ['--soak-frames', '100000'],
  env : {'GST_PLUGIN_PATH' : plugin_build_dir},
  timeout : 1800,
)

# The soak as a test: 100 000 frames, resident memory flat after warm-up.
test('soak/100000-frames', bench_element,
  args : ['--size', '160x120', '--soak-frames', '100000',
    '--max-growth-kib', '1024'],
  env : {'GST_PLUGIN_PATH' : plugin_build_dir},
  timeout : 600,
  suite : 'soak',
  is_parallel : false,
)

executable('noise-probe',
  files('noise-probe.cpp'),
  dependencies : [reldisp_core_dep, synthetic_dep],
)

executable('region-dump',
  files('region-dump.cpp'),
  dependencies : [reldisp_core_dep],
)
