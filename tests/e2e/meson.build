# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
e2e_pipeline_test = executable('e2e_pipeline_test', 'pipeline_test.cc',
  dependencies : [mcv_dep, gtest_dep, gst_dep, gstvideo_dep, gstapp_dep, mcvmeta_dep])
test('end-to-end pipelines', e2e_pipeline_test,
  env : test_env, suite : 'e2e', depends : mcvolume_plugin, timeout : 300)

e2e_scripts_test = executable('e2e_scripts_test', 'scripts_test.cc',
  include_directories : test_inc, dependencies : [mcv_devdata_dep, gtest_dep, gst_dep])
test('pipeline scripts', e2e_scripts_test,
  env : test_env, suite : 'e2e', depends : mcvolume_plugin, timeout : 300)

# Issue 13: measure-sequence.sh --combine passage on the development belt
# sequence through the real segmentation, every object within -2 ... +5 % of
# its exact volume and a mean absolute error of at most 2 %; skipped without
# the development data. Also in suite 'passage' with the library's test.
e2e_passage_sequence_test = executable('e2e_passage_sequence_test', 'passage_sequence_test.cc',
  include_directories : test_inc, dependencies : [mcv_devdata_dep, gtest_dep, gst_dep])
test('passage of the development sequence', e2e_passage_sequence_test,
  env : test_env, suite : ['e2e', 'passage'], depends : mcvolume_plugin, timeout : 600)

e2e_realistic_segmentation_test = executable('e2e_realistic_segmentation_test',
  'realistic_segmentation_test.cc',
  dependencies : [mcv_dep, gtest_dep, gst_dep, gstvideo_dep, gstapp_dep, opencv_dep])
# Issue 4's accuracy target on this project's own realistic renders: every
# view of an orange ball and egg (mcvscenesrc), a low-saturation potato and a
# pale egg (lib/render through appsrc) at IoU >= 0.97 against the exact
# silhouette (measured 0.993-0.998), the empty belt empty, two objects two
# silhouettes. Part of the normal run; `--suite realistic` runs it alone.
test('segmentation of realistic renders', e2e_realistic_segmentation_test,
  env : test_env, suite : ['e2e', 'realistic'], depends : mcvolume_plugin, timeout : 600)

# Every pipeline script sources pipelines/common.sh and its --help prints
# its header comment only; `meson install` into a staging folder, moved to
# another prefix, still finds its rig and measures the README's demo.
test('pipeline scripts, their help and a moved install', find_program('bash'),
  args : [files('pipeline_scripts_help_install_test.sh')],
  env : test_env, suite : 'e2e', depends : mcvolume_plugin, timeout : 300)

# The user's cc for the embedding example built with pkg-config (here and
# in tests/examples): the compiler itself, not a ccache in front of it.
cc_cmd = meson.get_compiler('c').cmd_array()
cc_prog = find_program(cc_cmd[0].endswith('ccache') and cc_cmd.length() > 1 ? cc_cmd[1] : cc_cmd[0])

# Configured with --prefix=/opt/gst-mcvolume (a build of its own, kept in
# tests/e2e/install-prefix), installed into a staging folder and used from
# there: everything below the prefix, the plugin's exports, gst-inspect-1.0
# and synthetic.sh on the staged plugin (the demo's 215.92 cm^3), the
# header built with the staged .pc file. The first run builds the library,
# plugin and tools once more (9 minutes measured on two busy cores); later
# runs rebuild only what changed (about a minute in all). Skipped in a
# sanitizer build (scripts/sanitize.sh), the layout being the same.
test('install under /opt/gst-mcvolume', find_program('bash'),
  args : [files('install_prefix_test.sh'), cc_prog.full_path(),
    meson.project_source_root() / 'docs' / 'examples' / 'measure-bus-and-meta.c',
    meson.project_source_root() / 'calibration' / 'rig' / 'default-rig.yml'],
  env : test_env, suite : 'e2e', timeout : 1200)
