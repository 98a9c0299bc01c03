# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Calibration: lib/calib unit tests, the mcv-calibrate binary on rendered
# captures of a synthetic five-camera rig, bad input, and the dev data.
calib_test_support = files('synthetic_rig.cc', 'calib_test_util.cc')

calib_unit_test = executable('calib-chessboard-test',
  'chessboard_test.cc', calib_test_support,
  dependencies : [mcv_dep, gtest_dep])
test('calib-chessboard', calib_unit_test,
  env : test_env, suite : 'calibration', timeout : 180)

# The captures of a rig rendered as a person would take them, for trying
# mcv-calibrate with no camera (the README's calibration example).
mcv_render_captures = executable('mcv-render-captures',
  'render_captures.cc', 'synthetic_rig.cc',
  dependencies : [mcv_dep, dependency('glib-2.0')])

# The tests below run the real binary: meson passes its path.
calib_tool_test = executable('calib-tool-test',
  'tool_test.cc', calib_test_support,
  dependencies : [mcv_dep, gtest_dep])
test('calib-tool', calib_tool_test, args : [mcv_calibrate],
  env : test_env, suite : 'calibration', timeout : 300, is_parallel : true)

calib_dev_test = executable('calib-dev-data-test',
  'dev_data_test.cc', calib_test_support,
  dependencies : [mcv_devdata_dep, gtest_dep])
test('calib-dev-data', calib_dev_test, args : [mcv_calibrate],
  env : test_env, suite : 'calibration', timeout : 300)

# The README's calibration example, taken from README.md and run as written
# (mcv-render-captures, mcv-calibrate, pipelines/synthetic.sh).
calib_readme_test = executable('calib-readme-example-test',
  'readme_example_test.cc', 'calib_test_util.cc',
  include_directories : test_inc,
  dependencies : [mcv_dep, gtest_dep, dependency('glib-2.0')])
test('README calibration example', calib_readme_test,
  env : test_env, suite : ['calibration', 'e2e'], timeout : 600,
  depends : [mcvolume_plugin, mcv_calibrate, mcv_render_captures])

# Every command-line tool answers --version with the project's version and
# takes --opt=value as --opt value (tools/tool.h, on GOption).
test('tools --version and --opt=value', find_program('bash'),
  args : [files('tools_cli_test.sh'), meson.project_version(), mcv_fit_adjustment, mcv_accuracy,
    mcv_dev_report, mcv_passage_eval, mcv_calibrate],
  env : test_env, suite : 'calibration', timeout : 60)
