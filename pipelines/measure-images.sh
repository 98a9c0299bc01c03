#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# Measures one object from one image per camera.
#
#   pipelines/measure-images.sh [options] RIG IMAGE_0 IMAGE_1 [IMAGE_2 ...]
#
# IMAGE_N is camera_N's view (PNG or JPEG). Prints the gst-launch line on
# stderr, then one JSON record on stdout.
# Options:
#   --masks             the images are silhouette masks already (no segmentation)
#   --backgrounds B0,B1,...  empty-belt image per camera (background difference)
#   --points N          points per measurement (default 100000)
#   --segment "PROPS"   extra silhouettesegment properties, e.g. "open=7 close=7"
#   --measure "PROPS"   extra mcvolume properties, e.g. "bounds=paper seed=3"
set -euo pipefail
source "$(dirname -- "$(readlink -f -- "${BASH_SOURCE[0]}")")/common.sh"

mcv_shared_options --masks --backgrounds --points --segment --measure
mcv_parse_options --operands 3 "$@"
set -- "${mcv_operands[@]}"
rig="$1"; shift
mcv_need_file "rig file" "$rig"
mcv_need_gst_launch

launch="mcvolume name=mcv rig=$(mcv_q "$rig") points=$points $measure_props ! fdsink fd=1"
n=0
for img in "$@"; do
  mcv_need_file "image" "$img"
  mcv_camera_branch "$n" "filesrc location=$(mcv_q "$img") ! decodebin ! videoconvert" "imagefreeze num-buffers=1"
  n=$((n + 1))
done

mcv_exec_launch -q
