#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# The live rig: one v4l2src per camera, each segmented and matched in
# mcvolume; one JSON record per frame set on stdout (or --output FILE).
#
#   pipelines/live.sh [options] RIG DEVICE_0 DEVICE_1 [DEVICE_2 ...]
#
# DEVICE_N (e.g. /dev/video0) is camera_N of the rig file.
# Options:
#   --caps CAPS         camera caps (default image/jpeg,width=1280,height=720,framerate=30/1;
#                       raw cameras: video/x-raw,width=1280,height=720,framerate=30/1)
#   --backgrounds B0,B1,...  empty-belt image per camera
#   --learn-background N     learn the empty belt from each camera's first N frames
#   --latency NS        extra mcvolume latency in ns, for cameras with jittery
#                       timestamps (default 33000000: one frame at 30 fps)
#   --points N          points per measurement (default 100000)
#   --output FILE       write the JSON lines to FILE instead of stdout
set -euo pipefail
source "$(dirname -- "$(readlink -f -- "${BASH_SOURCE[0]}")")/common.sh"

mcv_shared_options --caps --backgrounds
mcv_option --learn-background learn 0
mcv_option --latency latency 33000000
mcv_shared_options --points --output
mcv_parse_options --operands 3 "$@"
set -- "${mcv_operands[@]}"
rig="$1"; shift
mcv_need_file "rig file" "$rig"
mcv_need_gst_launch

launch="mcvolume name=mcv rig=$(mcv_q "$rig") points=$points latency=$latency ! $(mcv_records_sink)"
n=0
for dev in "$@"; do
  mcv_camera_branch "$n" "v4l2src device=$dev do-timestamp=true ! $caps ! $(mcv_decoder "$caps")" \
    "queue max-size-buffers=2 leaky=downstream"
  n=$((n + 1))
done

mcv_exec_launch -q -e
