e2e_pipeline_test = executable('e2e_pipeline_test', 'pipeline_test.cc',
  dependencies : [mcv_dep, gtest_dep, gst_dep, gstvideo_dep, gstapp_dep, mcvmeta_dep])
test('end-to-end pipelines', e2e_pipeline_test,
  env : test_env, suite : 'e2e', depends : mcvolume_plugin, timeout : 300)

e2e_scripts_test = executable('e2e_scripts_test', 'scripts_test.cc',
  dependencies : [mcv_dep, gtest_dep, gst_dep])
test('pipeline scripts', e2e_scripts_test,
  env : test_env, suite : 'e2e', depends : mcvolume_plugin, timeout : 300)

e2e_realistic_segmentation_test = executable('e2e_realistic_segmentation_test',
  'realistic_segmentation_test.cc',
  dependencies : [gtest_dep, gst_dep, gstvideo_dep, gstapp_dep, opencv_dep])
# An open accuracy target (issue 4): on this project's own realistic renders
# the side views' dark undersides are still lost (IoU 0.77-0.88 measured;
# the independent dev renders pass, tests/segment). Run with
# `meson test -C build --suite targets`; the default run leaves it out.
test('segmentation of realistic renders', e2e_realistic_segmentation_test,
  env : test_env, suite : 'targets', depends : mcvolume_plugin, timeout : 300)
