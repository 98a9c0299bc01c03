#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# The synthetic five-camera demo: mcvscenesrc renders the paper's ball
# (r = 36.8 mm, 208.75 cm^3) from each camera of the default rig, each view
# goes through silhouettesegment, and mcvolume measures it.
#
#   pipelines/synthetic.sh [--points N] [--frames N] [--sampler sobol|random]
#                          [--bounds tight|paper] [--rig FILE] [--radius MM]
#
# --rig defaults to the sample rig beside the script (calibration/rig in the
# source tree, share/gst-mcvolume/rig when installed). Prints the gst-launch
# line, then one line per measurement and the true volume beside it. Needs
# the plugin on GST_PLUGIN_PATH_1_0 (or installed).
set -euo pipefail
source "$(dirname -- "$(readlink -f -- "${BASH_SOURCE[0]}")")/common.sh"

mcv_shared_options --points
mcv_option --frames frames 1
mcv_option --sampler sampler sobol
mcv_option --bounds bounds tight
mcv_option --rig rig
mcv_option --radius radius 36.8
mcv_parse_options --no-operands "$@"
mcv_rig_or_sample
mcv_need_gst_launch

launch="mcvolume name=mcv rig=$(mcv_q "$rig") points=$points sampler=$sampler bounds=$bounds ! fdsink fd=1"
for cam in 0 1 2 3 4; do
  mcv_camera_branch "$cam" "mcvscenesrc camera=$cam radius=$radius num-buffers=$frames"
done

echo "gst-launch-1.0 -q $(mcv_show_launch "$launch")" >&2
mcv_launch_words
out="$(gst-launch-1.0 -q "${mcv_words[@]}")"
echo "$out"

true_cm3="$(awk -v r="$radius" 'BEGIN { printf "%.2f", 4.0 / 3.0 * 3.14159265358979 * r * r * r / 1000.0 }')"
echo "$out" | while IFS= read -r line; do
  [ -n "$line" ] || continue
  vol="$(printf '%s' "$line" | sed -n 's/.*"volume":\([-0-9.eE+]*\).*/\1/p')"
  se="$(printf '%s' "$line" | sed -n 's/.*"stderr":\([-0-9.eE+]*\).*/\1/p')"
  printf 'measured volume: %.2f cm^3 +- %.3f cm^3 (standard error)   true volume: %s cm^3 (sphere, r = %s mm)\n' \
    "$vol" "$se" "$true_cm3" "$radius"
done
