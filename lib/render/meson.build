mcv_lib_sources += files(
  'shapes.cc',
  'mesh.cc',
  'renderer.cc',
  'belt_scene.cc',
  'default_rig.cc',
)
