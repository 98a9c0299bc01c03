# Render module: shapes, renderer, default rig, and the mcvscenesrc element.
render_unit_tests = {
  'shapes': 'shapes_test.cc',
  'renderer': 'renderer_test.cc',
  'rig': 'rig_test.cc',
}
foreach name, src : render_unit_tests
  exe = executable('render_' + name + '_test', src,
    dependencies : [mcv_dep, gtest_dep, opencv_dep],
    include_directories : [test_inc])
  test('render_' + name, exe, env : test_env, suite : 'render', timeout : 120)
endforeach

# Not tests: a visual check with timings, and the writer of the shipped
# calibration/rig files.
executable('render_preview', 'render_preview.cc', dependencies : [mcv_dep, opencv_dep])
executable('write_default_rig', 'write_default_rig.cc', dependencies : [mcv_dep])
