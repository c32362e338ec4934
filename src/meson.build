reldisp_core_sources = files(
  'analyzer.cpp',
  'canvas.cpp',
  'scene.cpp',
  'camera-motion.cpp',
  'motion-kernels.cpp',
)

# Static and position independent: linked into the plugin and the tests,
# with only the C API visible.
reldisp_core = static_library('reldisp-core',
  reldisp_core_sources,
  # The motion pass is written for the vectoriser, which -O3 turns on fully.
  cpp_args : ['-DRELDISP_CORE_COMPILATION', '-O3'],
  gnu_symbol_visibility : 'hidden',
  pic : true,
  dependencies : [opencv_dep],
)

reldisp_core_dep = declare_dependency(
  link_with : reldisp_core,
  include_directories : include_directories('.'),
)
