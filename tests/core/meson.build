# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Unit tests of lib/core: each against a known answer (a synthetic camera of
# known parameters, an exact shape), tolerances from the estimator's own
# standard error.
core_test_rig = static_library('core-test-rig', 'test_rig.cc',
  dependencies : [mcv_dep, opencv_dep])
core_test_rig_dep = declare_dependency(link_with : core_test_rig,
  dependencies : [mcv_dep, opencv_dep, gtest_dep])

foreach name : ['camera', 'calibration', 'bounds', 'lp', 'sampler', 'estimator', 'measure',
                'mask_extent', 'mask', 'clip_mask', 'consistency', 'frame_set', 'record']
  exe = executable('core-' + name + '-test', name + '_test.cc',
    dependencies : core_test_rig_dep)
  test('core-' + name, exe, env : test_env, suite : 'core',
    timeout : 120)
endforeach

# The fast Monte Carlo kernel against the straightforward projection.
core_kernel_test = executable('core-kernel-test', 'kernel_test.cc',
  dependencies : core_test_rig_dep)
test('core-kernel', core_kernel_test, env : test_env, suite : 'core', timeout : 300)

# Sub-pixel silhouettes from soft masks (core/subpixel.h).
core_subpixel_test = executable('core-subpixel-test', 'subpixel_test.cc',
  dependencies : core_test_rig_dep)
test('core-subpixel', core_subpixel_test, env : test_env, suite : ['core', 'segment'],
  timeout : 300)
