# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
subdir('meta')

gst_plugin_cpp_args = ['-DHAVE_CONFIG_H', '-DGST_USE_UNSTABLE_API']

# The meta library is in <libdir>, one folder above the plugin's default
# <libdir>/gstreamer-1.0: the plugin finds it there under any prefix, also
# staged (DESTDIR) or moved, without LD_LIBRARY_PATH. Not for the prefix
# /usr, where the dynamic linker looks anyway.
plugin_map = meson.current_source_dir() / 'gstmcvolume.map'
plugin_rpath = ''
if get_option('gst_plugins_dir') == '' and get_option('prefix') != '/usr'
  plugin_rpath = '$ORIGIN/..'
endif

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
  # Only what GST_PLUGIN_DEFINE declares for GStreamer's loader is exported
  # (gstmcvolume.map), not the elements' functions, the core library's mcv::
  # code linked in statically, or the C++ templates they instantiate (which
  # libstdc++ marks visible whatever -fvisibility says).
  gnu_symbol_visibility : 'inlineshidden',
  link_args : ['-Wl,--version-script=' + plugin_map],
  link_depends : plugin_map,
  install : true,
  install_dir : plugins_install_dir,
  install_rpath : plugin_rpath)
