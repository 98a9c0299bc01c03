# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
subdir('meta')

gst_plugin_cpp_args = ['-DHAVE_CONFIG_H', '-DGST_USE_UNSTABLE_API']

mcvolume_plugin = library('gstmcvolume',
  'plugin.cc',
  'gstmcvutil.cc',
  'gstsilhouettesegment.cc',
  'gstmcvolume.cc',
  'gstmcvolumeenums.cc',
  'gstmcvolumepad.cc',
  'gstmcvolumeset.cc',
  'gstmcvrecord.cc',
  'gstmcvscenesrc.cc',
  'gstmcvframe.cc',
  'gstmcvmqttsink.cc',
  cpp_args : gst_plugin_cpp_args,
  include_directories : [config_inc],
  dependencies : [mcv_dep, gst_dep, gstbase_dep, gstvideo_dep, mcvmeta_dep,
    mcv_plant_dep, mosquitto_dep],
  install : true,
  install_dir : plugins_install_dir)
