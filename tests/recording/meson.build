# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Recording and replay (pipelines/record.sh, pipelines/replay.sh), run as a
# user runs them. The scripts call gst-launch-1.0; the discoverer checks the
# file's tracks.
gstpbutils_rec_dep = dependency('gstreamer-pbutils-1.0', version : gst_req)
recording_test = executable('recording_test', 'recording_test.cc',
  include_directories : test_inc, dependencies : [gtest_dep, gst_dep, gstpbutils_rec_dep])
test('record and replay', recording_test,
  env : test_env, suite : 'production', depends : mcvolume_plugin, timeout : 240)
