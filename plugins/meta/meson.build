# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# The meta API as a small installed library, so applications can read
# measurements from buffers (pkg-config: gstmcvolumemeta-1.0). The header is
# included as <gst/mcvolume/gstmcvolumemeta.h>, like GStreamer's own
# libraries: installed in <includedir>/gstreamer-1.0/gst/mcvolume, the .pc
# file giving <includedir>/gstreamer-1.0; in the build tree this folder is
# the include directory, gst/mcvolume/ below it.
mcvmeta_lib = library('gstmcvolumemeta-1.0', 'gstmcvolumemeta.c',
  dependencies : [gst_dep],
  version : meson.project_version(),
  install : true)
install_headers('gst' / 'mcvolume' / 'gstmcvolumemeta.h', subdir : 'gstreamer-1.0' / 'gst' / 'mcvolume')
mcvmeta_dep = declare_dependency(link_with : mcvmeta_lib,
  include_directories : include_directories('.'),
  dependencies : [gst_dep])
pkg = import('pkgconfig')
pkg.generate(mcvmeta_lib,
  name : 'gstmcvolumemeta-1.0',
  description : 'GstMcVolumeMeta: volume measurements on GStreamer buffers',
  subdirs : ['gstreamer-1.0'],
  requires : ['gstreamer-1.0'])
