# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# The embedding examples of docs/EMBEDDING.md, built and run as a user would.
examples_dir = meson.project_source_root() / 'docs' / 'examples'
examples_rig = meson.project_source_root() / 'calibration' / 'rig' / 'default-rig.yml'

# (a) C, built by meson against the build tree's meta library.
measure_bus_and_meta = executable('measure-bus-and-meta',
  examples_dir / 'measure-bus-and-meta.c',
  dependencies : [mcvmeta_dep, gst_dep])
test('embedding C example, bus and meta agree', find_program('check-c-example.sh'),
  args : [measure_bus_and_meta, examples_rig],
  env : test_env, suite : 'production', depends : mcvolume_plugin, timeout : 120)

# (a) again, built the way EMBEDDING.md tells a user to: cc and pkg-config
# (the build tree's uninstalled gstmcvolumemeta-1.0.pc stands in for the
# installed one).
# (cc_prog: the user's cc, tests/e2e/meson.build.)
test('embedding C example built with pkg-config', find_program('check-c-pkg-config.sh'),
  args : [cc_prog.full_path(), examples_dir / 'measure-bus-and-meta.c', examples_rig],
  env : test_env, suite : 'production', depends : [mcvolume_plugin, mcvmeta_lib],
  timeout : 120)

# (b) Python with PyGObject. Debian's python3-gi is in the system Python's
# dist-packages; prefer /usr/bin/python3 over another python3 on PATH.
python_gi = find_program('/usr/bin/python3', 'python3', required : false)
if python_gi.found()
  test('embedding Python example reads the bus', find_program('check-python-example.sh'),
    args : [python_gi.full_path(), examples_dir / 'measure-bus.py', examples_rig],
    env : test_env, suite : 'production', depends : mcvolume_plugin, timeout : 120)
endif
