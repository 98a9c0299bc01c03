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
