reldisp_core_sources = files(
  'analyzer.cpp',
  'canvas.cpp',
  'scene.cpp',
  'scene-world.cpp',
  'camera-motion.cpp',
  'block-division.cpp',
  'block-grid.cpp',
  'depth-check.cpp',
  'thin-bands.cpp',
  'motion-profile.cpp',
  'noise-estimate.cpp',
  'objects.cpp',
  'object-finding.cpp',
  'object-hold.cpp',
  'object-tracker.cpp',
  'time-offset.cpp',
  'lens.cpp',
  'patch-agreement.cpp',
  'motion-kernels.cpp',
  'motion-kernels-baseline.cpp',
)
# The copy in the coarse pass stays fused with the difference it is read
# for, instead of being split out into a memcpy() of the same row.
kernel_args = ['-O3'] + cxx.get_supported_arguments('-fno-tree-loop-distribute-patterns')
core_cpp_args = ['-DRELDISP_CORE_COMPILATION'] + kernel_args
core_objects = []

# The same kernels for AVX2, chosen at run time where the processor has it.
if host_machine.cpu_family() == 'x86_64' and cxx.has_argument('-mavx2')
  kernels_avx2 = static_library('reldisp-kernels-avx2',
    files('motion-kernels-avx2.cpp'),
    cpp_args : kernel_args + ['-mavx2'],
    gnu_symbol_visibility : 'hidden',
    pic : true,
  )
  core_objects += kernels_avx2.extract_all_objects(recursive : false)
  core_cpp_args += ['-DRELDISP_HAVE_AVX2_KERNELS']
endif

# The synthetic scene's noise pass, vectorised: without errno and trap
# semantics, which keep the compiler from it (the values are the same).
scene_noise = static_library('reldisp-scene-noise',
  files('scene-noise.cpp'),
  cpp_args : core_cpp_args + ['-fno-math-errno', '-fno-trapping-math'],
  gnu_symbol_visibility : 'hidden',
  pic : true,
)
core_objects += scene_noise.extract_all_objects(recursive : false)

# Static and position independent: linked into the plugin and the tests,
# with only the C API visible.
reldisp_core = static_library('reldisp-core',
  reldisp_core_sources,
  # The motion pass is written for the vectoriser, which -O3 turns on fully.
  cpp_args : core_cpp_args,
  objects : core_objects,
  gnu_symbol_visibility : 'hidden',
  pic : true,
  dependencies : [opencv_dep],
)

reldisp_core_dep = declare_dependency(
  link_with : reldisp_core,
  include_directories : include_directories('.'),
)
