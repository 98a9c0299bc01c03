# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# The pipeline scripts go to share/gst-mcvolume/pipelines, beside the sample
# rig in share/gst-mcvolume/rig (calibration/meson.build): common.sh finds
# the rig at ../rig from the scripts' own folder, so an installed, staged or
# moved prefix works as the source tree does. Tagged runtime, with the rig,
# so `meson install --tags runtime` has them too.
pipelines_install_dir = get_option('datadir') / 'gst-mcvolume' / 'pipelines'
install_data('synthetic.sh', 'measure-images.sh', 'measure-sequence.sh', 'live.sh', 'record.sh',
  'replay.sh',
  'capture.sh',
  install_dir : pipelines_install_dir,
  install_mode : 'rwxr-xr-x',
  install_tag : 'runtime')
# Sourced by every script, not run.
install_data('common.sh',
  install_dir : pipelines_install_dir,
  install_mode : 'rw-r--r--',
  install_tag : 'runtime')
