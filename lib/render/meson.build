mcv_lib_sources += files(
  'shapes.cc',
  'mesh.cc',
  'renderer.cc',
  'default_rig.cc',
)
