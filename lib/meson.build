# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# The core library: no GStreamer in its public API. Each module folder appends
# its sources to mcv_lib_sources; headers are included as "module/name.h".
mcv_lib_sources = []
subdir('core')
subdir('segment')
subdir('render')
subdir('calib')

lib_inc = include_directories('.')
mcv_lib = static_library('mcv', mcv_lib_sources,
  include_directories : [lib_inc, config_inc],
  dependencies : [opencv_dep, eigen_dep, thread_dep],
  pic : true)
# config.h (config_inc) too: the tools print its MCV_VERSION.
mcv_dep = declare_dependency(link_with : mcv_lib,
  include_directories : [lib_inc, config_inc],
  dependencies : [opencv_dep, eigen_dep, thread_dep])
subdir('plant')
