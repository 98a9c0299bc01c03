# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
mcvolume_element_test = executable('mcvolume_test', 'mcvolume_test.cc',
  dependencies : [mcv_dep, gtest_dep, gstcheck_dep, gst_dep, gstvideo_dep, mcvmeta_dep])
test('mcvolume element', mcvolume_element_test,
  env : test_env, suite : 'elements', depends : mcvolume_plugin, timeout : 120)

mcvolume_faults_test = executable('mcvolume_faults_test', 'mcvolume_faults_test.cc',
  dependencies : [mcv_dep, gtest_dep, gstcheck_dep, gst_dep, gstvideo_dep, gstapp_dep,
    mcvmeta_dep])
test('mcvolume faults', mcvolume_faults_test,
  env : test_env, suite : 'elements', depends : mcvolume_plugin, timeout : 180)

# gst-inspect's view: one Author, GstMcVolume... type names, and `blur`
# (mcvscenesrc's old name of blur-sigma, a deprecated alias).
inspect_names_test = executable('inspect_names_test', 'inspect_names_test.cc',
  include_directories : test_inc,
  dependencies : [gtest_dep, gst_dep, gstvideo_dep, gstapp_dep])
test('element names and aliases', inspect_names_test,
  env : test_env, suite : 'elements', depends : mcvolume_plugin, timeout : 120)

mcvolume_identity_test = executable('mcvolume_identity_test', 'mcvolume_identity_test.cc',
  dependencies : [mcv_dep, gtest_dep, gstcheck_dep, gst_dep, gstvideo_dep])
test('mcvolume identity and stats', mcvolume_identity_test,
  env : test_env, suite : 'elements', depends : mcvolume_plugin, timeout : 120)
