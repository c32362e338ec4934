bench_core = executable('bench-core',
  files('bench-core.cpp'),
  dependencies : [reldisp_core_dep, synthetic_dep, opencv_dep],
)
benchmark('core', bench_core, timeout : 600)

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
