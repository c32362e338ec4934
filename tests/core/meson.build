core_test = executable('test-core',
  files('test-core.cpp'),
  cpp_args : ['-UG_DISABLE_ASSERT'],
  dependencies : [reldisp_core_dep, synthetic_dep, glib_dep],
)

# One meson test per case, so failures are named and cases run in parallel.
foreach case : [
    'params', 'bad-input', 'size-change-resets', 'time-resets',
    'edges-at-known-positions', 'against-reference', 'shifted-textures',
    'static-noise', 'border', 'vertical-offset', 'distance', 'stale-camera',
    'masks', 'independent-instances', 'no-motion', 'min-pixels',
    'static-noise-10000', 'top-bottom-borders',
  ]
  test('core/' + case, core_test,
    args : ['--tap', '-p', '/core/' + case],
    protocol : 'tap',
    env : test_env,
    timeout : 300,
    suite : 'core',
  )
endforeach

scene_test = executable('test-scene',
  files('test-scene.cpp'),
  cpp_args : ['-UG_DISABLE_ASSERT'],
  dependencies : [reldisp_core_dep, glib_dep],
)
foreach case : [
    'deterministic', 'parallel-geometry', 'convergence-geometry',
    'vertical-shift', 'scenarios-move', 'bad-arguments',
  ]
  test('scene/' + case, scene_test,
    args : ['--tap', '-p', '/scene/' + case],
    protocol : 'tap',
    env : test_env,
    timeout : 120,
    suite : 'core',
  )
endforeach

objects_test = executable('test-objects',
  files('test-objects.cpp'),
  cpp_args : ['-UG_DISABLE_ASSERT'],
  dependencies : [reldisp_core_dep, synthetic_dep, glib_dep],
)
foreach case : [
    'two-figures', 'crossing', 'smoothing', 'calibrate-convergent',
    'calibrate-two-points', 'vertical-offset-estimate', 'unmatched-region',
    'far-disparity',
  ]
  test('objects/' + case, objects_test,
    args : ['--tap', '-p', '/objects/' + case],
    protocol : 'tap',
    env : test_env,
    timeout : 300,
    suite : 'core',
  )
endforeach
