#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# Measures the objects of a moving belt recorded as image files: one
# numbered sequence per camera (frame k of every camera taken at the same
# moment), one record per object by default (trigger=per-object).
#
#   pipelines/measure-sequence.sh [options] RIG PATTERN_0 PATTERN_1 [PATTERN_2 ...]
#
# PATTERN_N is camera_N's frames as a printf pattern, e.g. cam0/%05d.png
# (PNG or JPEG; numbering from --start). Prints the gst-launch line on
# stderr, then the JSON records on stdout, one per line.
# Options:
#   --framerate F       frames per second of the sequences (default 10/1): the
#                       frame times the cameras are matched by
#   --start N           index of the first frame (default 0)
#   --frames N          frames per camera (default: until the files run out)
#   --backgrounds B0,B1,...  empty-belt image per camera (background difference)
#   --masks             the frames are silhouette masks already (no segmentation)
#   --trigger T         per-object (default) or every-set
#   --combine C         per-object: median (default), mean, or passage (one
#                       measurement over every view of an object's passage)
#   --points N          points per measurement (default 100000)
#   --segment "PROPS"   extra silhouettesegment properties, e.g. "open=7 close=7"
#   --measure "PROPS"   extra mcvolume properties, e.g. "combine=mean seed=3"
set -euo pipefail
source "$(dirname -- "$(readlink -f -- "${BASH_SOURCE[0]}")")/common.sh"

mcv_option --framerate framerate 10/1
mcv_option --start start 0
mcv_option --frames frames -1
mcv_option --trigger trigger per-object
mcv_option --combine combine median
mcv_shared_options --backgrounds --masks --points --segment --measure
mcv_parse_options --operands 3 "$@"
set -- "${mcv_operands[@]}"
case "$framerate" in
  */*) ;;
  *) framerate="$framerate/1" ;;
esac
[[ "$framerate" =~ ^[1-9][0-9]*/[1-9][0-9]*$ ]] ||
  mcv_die 2 "--framerate '$framerate' is not N or N/D (e.g. 10/1)"
[[ "$start" =~ ^[0-9]+$ ]] || mcv_die 2 "--start '$start' is not a frame index"
case "$trigger" in
  per-object|every-set) ;;
  *) mcv_die 2 "--trigger must be per-object or every-set, not '$trigger'" ;;
esac
case "$combine" in
  median|mean|passage) ;;
  *) mcv_die 2 "--combine must be median, mean or passage, not '$combine'" ;;
esac
[ "$combine" = median ] || [ "$trigger" = per-object ] ||
  mcv_die 2 "--combine $combine needs --trigger per-object (every-set records are not combined)"
combine_props=""
if [ "$combine" != median ]; then combine_props=" combine=$combine"; fi
rig="$1"; shift
mcv_need_file "rig file" "$rig"
mcv_need_gst_launch

num_buffers="$(mcv_num_buffers "$frames")"
launch="mcvolume name=mcv rig=$(mcv_q "$rig") points=$points trigger=$trigger$combine_props $measure_props ! fdsink fd=1"
n=0
for pattern in "$@"; do
  case "$pattern" in
    *%*d*) ;;
    *) mcv_die 2 "'$pattern' is not a printf pattern for numbered frames (e.g. cam$n/%05d.png)" ;;
  esac
  # shellcheck disable=SC2059
  first="$(printf "$pattern" "$start")"
  [ -f "$first" ] || mcv_die 1 "camera $n: first frame '$first' not found"
  case "$first" in
    *.png|*.PNG) caps="image/png,framerate=$framerate"; decode="pngdec" ;;
    *.jpg|*.jpeg|*.JPG|*.JPEG) caps="image/jpeg,framerate=$framerate"; decode="jpegdec" ;;
    *) mcv_die 1 "camera $n: '$first' is neither PNG nor JPEG" ;;
  esac
  # multifilesrc stamps frame k (from --start) at k / framerate, so frame k
  # of every camera falls into one set.
  mcv_camera_branch "$n" \
    "multifilesrc location=$(mcv_q "$pattern") start-index=$start index=$start $num_buffers caps=$caps ! $decode ! videoconvert" \
    "queue"
  n=$((n + 1))
done

mcv_exec_launch -q
