# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# Golden records: seeded pipelines whose output must match the files in
# records/ to the last byte (golden_test.cc says how to regenerate them).
golden_test = executable('golden_test', 'golden_test.cc',
  dependencies : [gtest_dep, gst_dep, gstvideo_dep, gstapp_dep, opencv_dep, mcvmeta_dep])
test('golden records', golden_test,
  env : test_env, suite : 'golden', depends : mcvolume_plugin, timeout : 600)
