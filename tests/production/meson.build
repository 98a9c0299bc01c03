# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Production-line behaviour: several objects at once, one record per object.
# [source, test name, timeout in seconds (30 is meson's default), the
# dependencies beyond lib and GoogleTest, the plugins the test loads].
foreach t : [
    ['objects_test.cc', 'several objects at once', 300, [], []],
    ['tracker_test.cc', 'one record per object', 30, [], []],
    ['per_object_test.cc', 'per-object trigger on a belt', 300,
     [gstcheck_dep, gst_dep, gstvideo_dep, mcvmeta_dep], [mcvolume_plugin]],
    ['shared_views_test.cc', 'objects sharing a view', 600, [], []]]
  exe = executable('production_' + t[0].replace('.cc', ''), t[0],
    dependencies : [mcv_dep, gtest_dep] + t[3])
  test(t[1], exe, env : test_env, suite : 'production', timeout : t[2], depends : t[4])
endforeach

production_passage_test = executable('production_passage_test', 'passage_test.cc',
  dependencies : [mcv_devdata_dep, gtest_dep])
# Suite 'passage' as well: the heaviest test, to be run or left out by name.
test('passage hull', production_passage_test,
  env : test_env, suite : ['production', 'passage'], timeout : 600)
