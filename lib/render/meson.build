# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
mcv_lib_sources += files(
  'shapes.cc',
  'mesh.cc',
  'renderer.cc',
  'belt_scene.cc',
  'default_rig.cc',
)
