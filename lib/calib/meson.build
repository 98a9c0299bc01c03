# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Chessboard calibration: detection with the orientation check, intrinsics
# with outlier rejection, the world frame from the flat board, annotation,
# the planar-board renderer the tests calibrate against, and the cameras'
# canonical text the record's calibration hash is taken of.
mcv_lib_sources += files(
  'chessboard.cc',
  'calibrate.cc',
  'board_render.cc',
  'fingerprint.cc',
)
