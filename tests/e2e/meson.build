# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
e2e_pipeline_test = executable('e2e_pipeline_test', 'pipeline_test.cc',
  dependencies : [mcv_dep, gtest_dep, gst_dep, gstvideo_dep, gstapp_dep, mcvmeta_dep])
test('end-to-end pipelines', e2e_pipeline_test,
  env : test_env, suite : 'e2e', depends : mcvolume_plugin, timeout : 300)

e2e_scripts_test = executable('e2e_scripts_test', 'scripts_test.cc',
  include_directories : test_inc, dependencies : [mcv_devdata_dep, gtest_dep, gst_dep])
test('pipeline scripts', e2e_scripts_test,
  env : test_env, suite : 'e2e', depends : mcvolume_plugin, timeout : 300)

e2e_realistic_segmentation_test = executable('e2e_realistic_segmentation_test',
  'realistic_segmentation_test.cc',
  dependencies : [mcv_dep, gtest_dep, gst_dep, gstvideo_dep, gstapp_dep, opencv_dep])
# Issue 4's accuracy target on this project's own realistic renders: every
# view of an orange ball and egg (mcvscenesrc), a low-saturation potato and a
# pale egg (lib/render through appsrc) at IoU >= 0.97 against the exact
# silhouette (measured 0.993-0.998), the empty belt empty, two objects two
# silhouettes. Part of the normal run; `--suite realistic` runs it alone.
test('segmentation of realistic renders', e2e_realistic_segmentation_test,
  env : test_env, suite : ['e2e', 'realistic'], depends : mcvolume_plugin, timeout : 600)

# Every pipeline script sources pipelines/common.sh and its --help prints
# its header comment only; `meson install` into a staging folder, moved to
# another prefix, still finds its rig and measures the README's demo.
test('pipeline scripts, their help and a moved install', find_program('bash'),
  args : [files('pipeline_scripts_help_install_test.sh')],
  env : test_env, suite : 'e2e', depends : mcvolume_plugin, timeout : 300)
