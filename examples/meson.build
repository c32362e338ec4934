executable('reldisp-core-demo',
  files('core-demo.cpp'),
  dependencies : [reldisp_core_dep, synthetic_dep],
)

print_distance = executable('print-distance',
  files('c/print-distance.c'),
  dependencies : [gst_dep, reldisp_meta_dep],
)
