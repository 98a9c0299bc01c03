# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# mcv-calibrate: the Zhang's-method calibration tool (docs/CALIBRATION.md).
# Its command line is the tools' (tools/tool.h, on GLib's GOption); tools/
# is configured after this folder, so tool.cc is built here as well.
mcv_calibrate = executable('mcv-calibrate', 'mcv-calibrate.cc', '..' / 'tools' / 'tool.cc',
  include_directories : [config_inc, include_directories('..' / 'tools')],
  dependencies : [mcv_dep, dependency('glib-2.0')],
  install : true)

# The sample rig's calibration files (the synthetic demo's rig, and examples
# of the format). The pipeline scripts find it at ../rig from their own
# folder (pipelines/common.sh).
install_data(
  'rig' / 'default-rig.yml',
  'rig' / 'cam0.yml', 'rig' / 'cam1.yml', 'rig' / 'cam2.yml', 'rig' / 'cam3.yml', 'rig' / 'cam4.yml',
  install_dir : get_option('datadir') / 'gst-mcvolume' / 'rig',
  install_tag : 'runtime')
