executable('reldisp-core-demo',
  files('core-demo.cpp'),
  dependencies : [reldisp_core_dep, synthetic_dep],
)
