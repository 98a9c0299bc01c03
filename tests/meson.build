# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Every test runs against the build tree's plugin on a private registry, so
# an installed copy can never make a test pass.
stock_plugins_dir = meson.current_build_dir() / 'stock-plugins'
run_command('link-stock-plugins.sh', gst_dep.get_variable('pluginsdir'), stock_plugins_dir,
  check : true)
test_env = environment()
test_env.set('GST_PLUGIN_PATH_1_0',
  meson.project_build_root() / 'plugins' + ':' + stock_plugins_dir)
test_env.set('GST_PLUGIN_SYSTEM_PATH_1_0', '')
test_env.set('GST_REGISTRY_1_0', meson.project_build_root() / 'tests' / 'test-registry.bin')
test_env.set('MCV_SOURCE_ROOT', meson.project_source_root())
test_env.set('MCV_VERSION', meson.project_version())
test_env.set('MCV_BUILD_ROOT', meson.project_build_root())
# The shared development data beside the checkout, when present.
test_env.set('MCV_DEV_DATA', meson.project_source_root() / '..' / 'shared' / 'data' / 'dev')

test_inc = include_directories('.')
subdir('core')
subdir('segment')
subdir('render')
subdir('elements')
subdir('e2e')
subdir('calibration')
subdir('quality')
subdir('production')
subdir('recording')
subdir('examples')
subdir('report')
subdir('fuzz')
subdir('golden')
subdir('plant')

# The layout of the C++ sources outside plugins/ (.clang-format; plugins/
# keeps GStreamer's element style).
test('format', find_program('bash'),
  args : [meson.project_source_root() / 'scripts' / 'check-format.sh'],
  suite : 'style', timeout : 300)

# Every source file and script carries its licence and copyright (LICENSE is
# the LGPL 2.1 the README names).
test('license', find_program('bash'),
  args : [meson.project_source_root() / 'scripts' / 'check-license.sh'],
  suite : 'style', timeout : 120)
