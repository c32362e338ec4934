gst_check_dep = dependency('gstreamer-check-1.0', version : gst_req)
gst_controller_dep = dependency('gstreamer-controller-1.0', version : gst_req)

# One executable per element test file, one meson test per case (run alone
# through GST_CHECKS, in an isolated registry, with the leaks tracer).
check_suites = {
  'reldisp' : ['elements/reldisp.c', [
    'test_measures_known_motion', 'test_metric_distance',
    'test_every_input_format', 'test_mixed_input_formats', 'test_output_modes',
    'test_annotation_every_output_format', 'test_repeated_buffers',
    'test_eos_one_then_both', 'test_flush_resets',
    'test_property_changes_while_playing', 'test_message_interval',
    'test_live_with_test_clock', 'test_meta_survives_transforms',
    'test_size_mismatch_is_an_error', 'test_pipeline_from_the_docs',
    'test_live_source_and_jpegenc',
  ]],
  'reldisptestsrc' : ['elements/reldisptestsrc.c', [
    'test_same_time_same_bytes', 'test_every_format_with_truth',
    'test_truth_messages_and_live',
  ]],
  'reldisp-robustness' : ['elements/reldisp-robustness.c', [
    'test_30_against_25_fps', 'test_30_against_29_97_fps',
    'test_randomly_dropped_frames', 'test_size_change_mid_stream',
    'test_out_of_range_properties', 'test_live_camera_stalls',
    'test_unlinked_pad_is_an_error', 'test_camera_removed_while_playing',
    'test_state_cycles', 'test_brightness_step',
  ]],
  'reldisp-pipelines' : ['elements/reldisp-pipelines.c', [
    'test_live_pipeline_runs_clean', 'test_slower_display_analyses_every_pair',
    'test_alpha_input_any_output', 'test_free_running_cameras',
    'test_cameras_at_different_rates',
    'test_only_the_plugins_the_tests_use',
  ]],
  'reldisp-properties' : ['elements/reldisp-properties.c', [
    'test_ranges_within_the_cores_check', 'test_lens_distortion_needs_hfov',
    'test_controlled_property_takes_effect', 'test_blurbs_name_units',
  ]],
  'reldisp-objects' : ['elements/reldisp-objects.c', [
    'test_two_objects_in_message_and_meta', 'test_max_objects_and_paper_mode',
    'test_min_confidence', 'test_hold_time', 'test_calibrate_signal',
    'test_vertical_offset_estimate',
    'test_disparity_range_contradiction',
  ]],
}

# Cases whose pass depends on the pipeline keeping up with the system clock
# (live sources into a synchronised sink) run alone: beside other tests under
# the sanitizers a live camera's frame arrives late and its pair goes stale,
# which is the load, not the element.
real_time_cases = [
  'test_live_pipeline_runs_clean', 'test_live_source_and_jpegenc',
  'test_camera_removed_while_playing', 'test_truth_messages_and_live',
]

foreach name, spec : check_suites
  exe = executable(name + '-check',
    files(spec[0]),
    # GST_END_TEST; is gst-check's convention, an extra ';' to -Wpedantic.
    c_args : ['-UG_DISABLE_ASSERT', '-UG_DISABLE_CAST_CHECKS', '-Wno-pedantic'],
    dependencies : [gst_check_dep, gst_controller_dep, gst_video_dep,
      reldisp_meta_dep, libm_dep],
  )
  foreach case : spec[1]
    env = environment(gst_check_env_vars)
    env.set('GST_CHECKS', case)
    env.set('GST_REGISTRY', meson.current_build_dir() / name + '-' + case + '.registry')
    test('elements/' + name + '/' + case, exe,
      env : env,
      timeout : 180,
      suite : 'elements',
      is_parallel : not real_time_cases.contains(case),
      depends : [reldisp_plugin, test_plugin_links],
    )
  endforeach
endforeach
