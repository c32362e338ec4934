# Run for a bounded time by the test suite; CI runs it in the sanitizer
# build (-Db_sanitize=address,undefined), where it matters.
fuzz_core = executable('fuzz-core',
  files('fuzz-core.cpp'),
  dependencies : [reldisp_core_dep, opencv_dep],
)
test('fuzz/core', fuzz_core,
  args : ['--seconds', get_option('fuzz_seconds').to_string()],
  timeout : get_option('fuzz_seconds') + 120,
  suite : 'fuzz',
)
