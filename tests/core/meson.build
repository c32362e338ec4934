# One executable per test file, one meson test per case, so that failures
# are named and cases run in parallel: the GTest path is /<prefix>/<case>.
core_suites = {
  'core' : ['test-core.cpp', 300, [
    'params', 'bad-input', 'size-change-resets', 'time-resets',
    'edges-at-known-positions', 'against-reference', 'shifted-textures',
    'static-noise', 'copied-frame-keeps-threshold', 'border', 'vertical-offset', 'distance', 'stale-camera',
    'kept-frames', 'masks', 'independent-instances', 'no-motion',
    'min-pixels',
    'static-noise-10000', 'top-bottom-borders',
  ]],
  'scene' : ['test-scene.cpp', 120, [
    'deterministic', 'parallel-geometry', 'convergence-geometry',
    'vertical-shift', 'scenarios-move', 'bad-arguments', 'noise-rows-exact',
  ]],
  'objects' : ['test-objects.cpp', 300, [
    'two-figures', 'crossing', 'smoothing', 'calibrate-convergent',
    'calibrate-two-points', 'vertical-offset-estimate',
    'vertical-offset-used', 'far-disparity',
  ]],
  'matching' : ['test-matching.cpp', 60, [
    'unmatched-region', 'stacked-movers-apart', 'ambiguous-partner-refused',
    'side-by-side-divided', 'side-by-side-across-a-gap',
    'side-by-side-at-one-depth-apart', 'side-by-side-at-one-depth-near',
    'side-by-side-at-two-depths',
    'near-edge-alone-paired', 'one-pair-trimmed-to-its-depth',
    'misplaced-together-refused', 'agreeing-pair-placed-further-dropped',
    'sliver-not-paired', 'pairs-agree-within-a-pixel',
    'cut-region-not-a-size', 'rows-offset-of-boxes',
  ]],
  'tracks' : ['test-tracks.cpp', 60, [
    'depth-jump-refused', 'held-through-a-pause',
    'depth-in-doubt-refuses-nothing', 'settled-depth-refuses-a-jump',
  ]],
  'crowd' : ['test-crowd.cpp', 600, [
    'no-gross-errors', 'crowd-no-gross-pairs', 'cross-both-measured',
    'pairs-within-a-pixel', 'pairs-at-noise-2', 'figures-measured',
    'cameras-at-different-heights',
    'sparse-mover-paired', 'doubtful-withheld',
    'crowd-far-alternative', 'arm-beside-a-walker', 'truth', 'tape-joins-nothing',
    'lone-tape-is-a-region',
  ]],
  'timing' : ['test-timing.cpp', 300, [
    'skew-from-timestamps', 'skew-estimated', 'different-rates',
    'unpaired-frame-offered-again', 'track-changes-mover',
  ]],
  'webcam' : ['test-webcam.cpp', 300, [
    'barrel-lens', 'lens-needs-hfov', 'blocky-noise', 'agreement-bounds',
    'extremity-peak',
  ]],
  'depth-check' : ['test-depth-check.cpp', 60, [
    'refutes-only-other-depths', 'each-frame-read-anew',
    'no-evidence-refutes-nothing', 'extremity-band-rows-that-move',
    'extremity-band-rows-of-a-tape', 'support-of-a-pair',
    'prefers-the-nearer-depth', 'runs-inside',
    'runs-short-mover-in-tall-region',
  ]],
  'division' : ['test-division.cpp', 60, [
    'side-by-side-divided', 'beside-a-taller-one-divided',
    'tape-passing-a-mover', 'arm-stays-with-its-body',
    'hand-beside-a-body-stays', 'limb-beside-a-body-stays',
  ]],
  'shape' : ['test-shape.cpp', 60, [
    'at-disparity', 'narrow-pairs-from-shape',
  ]],
  'kernels' : ['test-kernels.cpp', 60, [
    'strip-matches-definition', 'moving-blocks-match-definition',
  ]],
}

# Statistical plays of a minute of video or more in one case, which the
# sanitizer run leaves out with the crowd and timing files (five minutes and
# more under the sanitizers); the plain build runs them.
long_plays = ['objects/smoothing']

foreach prefix, spec : core_suites
  exe = executable('test-' + prefix,
    files(spec[0]),
    cpp_args : ['-UG_DISABLE_ASSERT'],
    dependencies : [reldisp_core_dep, synthetic_dep, glib_dep],
  )
  foreach case : spec[2]
    test(prefix + '/' + case, exe,
      args : ['--tap', '-p', '/' + prefix + '/' + case],
      protocol : 'tap',
      env : test_env,
      timeout : spec[1],
      # Each file its own suite as well: CI's sanitizer run leaves out the
      # long statistical plays (crowd, timing, long), which the plain build
      # runs.
      suite : ['core', prefix] +
        (long_plays.contains(prefix + '/' + case) ? ['long'] : []),
      # Started early, after the webcam runs (tests/meson.build).
      priority : (prefix in ['crowd', 'timing'] or
        long_plays.contains(prefix + '/' + case)) ? 5 : 0,
    )
  endforeach
endforeach

# The crowd scenario measured, printed (docs/limitations.md).
executable('crowd-report', files('crowd-report.cpp'),
  dependencies : [reldisp_core_dep, glib_dep],
)
