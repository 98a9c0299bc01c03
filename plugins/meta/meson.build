# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# The meta API as a small installed library, so applications can read
# measurements from buffers (pkg-config: gstmcvolumemeta-1.0).
mcvmeta_lib = library('gstmcvolumemeta-1.0', 'gstmcvolumemeta.c',
  dependencies : [gst_dep],
  version : '0.1.0',
  install : true)
install_headers('gstmcvolumemeta.h', subdir : 'gstreamer-1.0/gst/mcvolume')
mcvmeta_dep = declare_dependency(link_with : mcvmeta_lib,
  include_directories : include_directories('.'),
  dependencies : [gst_dep])
pkg = import('pkgconfig')
pkg.generate(mcvmeta_lib,
  name : 'gstmcvolumemeta-1.0',
  description : 'GstMcVolumeMeta: volume measurements on GStreamer buffers',
  subdirs : ['gstreamer-1.0/gst/mcvolume'],
  requires : ['gstreamer-1.0'])
