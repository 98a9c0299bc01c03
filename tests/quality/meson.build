# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Estimator quality: statistical tests with fixed seeds, tolerances from the
# estimators' own standard errors (docs/ACCURACY.md has the full figures).
foreach name : ['sampler', 'bounds', 'adaptive', 'carving', 'stratified']
  exe = executable('quality-' + name + '-test', name + '_quality_test.cc', 'quality_scenes.cc',
    dependencies : [mcv_dep, gtest_dep])
  test('quality-' + name, exe, env : test_env, suite : 'quality', timeout : 300)
endforeach
fit_exe = executable('quality-fit-adjustment-test', 'fit_adjustment_test.cc',
  dependencies : [dependency('gtest', main : false)])
test('quality-fit-adjustment', fit_exe, args : [mcv_fit_adjustment.full_path()],
  depends : mcv_fit_adjustment, env : test_env, suite : 'quality', timeout : 120)
