# Production-line behaviour: several objects at once, one record per object.
production_objects_test = executable('production_objects_test', 'objects_test.cc',
  dependencies : [mcv_dep, gtest_dep])
test('several objects at once', production_objects_test,
  env : test_env, suite : 'production', timeout : 300)

production_tracker_test = executable('production_tracker_test', 'tracker_test.cc',
  dependencies : [mcv_dep, gtest_dep])
test('one record per object', production_tracker_test,
  env : test_env, suite : 'production')

production_per_object_test = executable('production_per_object_test', 'per_object_test.cc',
  dependencies : [mcv_dep, gtest_dep, gstcheck_dep, gst_dep, gstvideo_dep, mcvmeta_dep])
test('per-object trigger on a belt', production_per_object_test,
  env : test_env, suite : 'production', depends : mcvolume_plugin, timeout : 300)

production_shared_views_test = executable('production_shared_views_test', 'shared_views_test.cc',
  dependencies : [mcv_dep, gtest_dep])
test('objects sharing a view', production_shared_views_test,
  env : test_env, suite : 'production', timeout : 600)

production_passage_test = executable('production_passage_test', 'passage_test.cc',
  dependencies : [mcv_devdata_dep, gtest_dep])
# Suite 'passage' as well: the heaviest test, to be run or left out by name.
test('passage hull', production_passage_test,
  env : test_env, suite : ['production', 'passage'], timeout : 600)
