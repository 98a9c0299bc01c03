# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Render module: shapes, renderer, default rig, and the mcvscenesrc element.
render_unit_tests = {
  'shapes': 'shapes_test.cc',
  'renderer': 'renderer_test.cc',
  'rig': 'rig_test.cc',
}
foreach name, src : render_unit_tests
  exe = executable('render_' + name + '_test', src,
    dependencies : [mcv_devdata_dep, gtest_dep, opencv_dep],
    include_directories : [test_inc])
  test('render_' + name, exe, env : test_env, suite : 'render', timeout : 300)
endforeach

# Not tests: a visual check with timings, the writer of the shipped
# calibration/rig files, and a writer of large test meshes (benchmarks).
executable('render_preview', 'render_preview.cc', dependencies : [mcv_dep, opencv_dep])
executable('write_default_rig', 'write_default_rig.cc', dependencies : [mcv_dep])
executable('write_test_mesh', 'write_test_mesh.cc', dependencies : [mcv_dep])

# The element, with GstHarness, against the build tree's plugin.
scenesrc_test = executable('render_scenesrc_test', 'scenesrc_test.cc',
  dependencies : [mcv_dep, gtest_dep, gstcheck_dep, gst_dep, gstbase_dep, gstvideo_dep, opencv_dep],
  include_directories : [test_inc])
test('render_scenesrc', scenesrc_test, env : test_env, suite : 'render', depends : mcvolume_plugin,
  timeout : 300)
