e2e_pipeline_test = executable('e2e_pipeline_test', 'pipeline_test.cc',
  dependencies : [mcv_dep, gtest_dep, gst_dep, gstvideo_dep, gstapp_dep, mcvmeta_dep])
test('end-to-end pipelines', e2e_pipeline_test,
  env : test_env, suite : 'e2e', depends : mcvolume_plugin, timeout : 300)

e2e_scripts_test = executable('e2e_scripts_test', 'scripts_test.cc',
  dependencies : [mcv_dep, gtest_dep, gst_dep])
test('pipeline scripts', e2e_scripts_test,
  env : test_env, suite : 'e2e', depends : mcvolume_plugin, timeout : 300)
