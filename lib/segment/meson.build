# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
mcv_lib_sources += files(
  'edges.cc',
  'formats.cc',
  'grey_fast.cc',
  'hysteresis.cc',
  'segmentation.cc',
  'threshold.cc',
)
