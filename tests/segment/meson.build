# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Segmentation: unit tests of lib/segment, the dev-render IoU check, and the
# silhouettesegment element under GstHarness.
segmentation_test = executable('segmentation_test',
  'segmentation_test.cc',
  include_directories : test_inc,
  dependencies : [mcv_dep, gtest_dep, opencv_dep])
test('segmentation', segmentation_test, env : test_env, suite : 'segment')

segmentation_dev_test = executable('segmentation_dev_test',
  'segmentation_dev_test.cc',
  include_directories : test_inc,
  dependencies : [mcv_devdata_dep, gtest_dep, opencv_dep])
test('segmentation-dev-renders', segmentation_dev_test, env : test_env, suite : 'segment',
  timeout : 120)

silhouettesegment_element_test = executable('silhouettesegment_element_test',
  'silhouettesegment_element_test.cc',
  include_directories : test_inc,
  dependencies : [gtest_dep, gstcheck_dep, gst_dep, gstvideo_dep, opencv_dep])
test('silhouettesegment-element', silhouettesegment_element_test, env : test_env,
  suite : 'segment', depends : mcvolume_plugin, timeout : 120)

soft_edges_dev_test = executable('soft_edges_dev_test',
  'soft_edges_dev_test.cc',
  include_directories : test_inc,
  dependencies : [mcv_devdata_dep, gtest_dep, opencv_dep])
test('soft-edges-dev-renders', soft_edges_dev_test, env : test_env, suite : 'segment',
  timeout : 300)

segmentation_fast_test = executable('segmentation_fast_test',
  'segmentation_fast_test.cc',
  include_directories : test_inc,
  dependencies : [mcv_dep, gtest_dep, opencv_dep])
test('segmentation-fast-paths', segmentation_fast_test, env : test_env, suite : 'segment')

# Sensor noise, exposure drift and JPEG on the dev renders against the
# volume (tools/devdata/perturb.h; issue 17).
perturbation_dev_test = executable('perturbation_dev_test',
  'perturbation_dev_test.cc',
  include_directories : test_inc,
  dependencies : [mcv_devdata_dep, gtest_dep, opencv_dep])
test('perturbation-dev-renders', perturbation_dev_test, env : test_env, suite : 'segment',
  timeout : 300)
