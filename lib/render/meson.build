mcv_lib_sources += files(
  'shapes.cc',
  'renderer.cc',
  'default_rig.cc',
)
