# Every test runs against the build tree's plugin on a private registry, so
# an installed copy can never make a test pass.
test_env = environment()
test_env.set('GST_PLUGIN_PATH_1_0', meson.project_build_root() / 'plugins')
test_env.set('GST_PLUGIN_SYSTEM_PATH_1_0', '')
test_env.set('GST_REGISTRY_1_0', meson.project_build_root() / 'tests' / 'test-registry.bin')
test_env.set('MCV_SOURCE_ROOT', meson.project_source_root())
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
