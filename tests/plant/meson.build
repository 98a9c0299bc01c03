# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# The plant link: the SQLite spool on its own.
plant_spool_test = executable('plant-spool-test', 'spool_test.cc',
  dependencies : [mcv_plant_dep, gtest_dep])
test('plant-spool', plant_spool_test, env : test_env, suite : 'plant', timeout : 60)

