# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# The development-renders report (tools/mcv-dev-report) on one dev scene:
# its numbers against ground_truth.json and masks of known error. Skipped
# (exit 77) without MCV_DEV_DATA.
report_dev_test = executable('report-dev-test', 'dev_report_test.cc',
  include_directories : test_inc,
  dependencies : [mcv_devdata_dep, dependency('gtest', main : false), gst_dep, opencv_dep])
test('report-dev', report_dev_test, args : [mcv_dev_report],
  env : test_env, suite : 'report', depends : mcvolume_plugin, timeout : 300)

# The tools' line formatting: never cuts a line.
tool_format_test = executable('tool-format-test', 'tool_format_test.cc',
  dependencies : [mcv_fit_input_dep, gtest_dep])
test('tool-format', tool_format_test, suite : 'report')
