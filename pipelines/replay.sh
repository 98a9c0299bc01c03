#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# Measures again from a recording made by record.sh: the file's video tracks,
# in order, are camera_0, camera_1, ... of the rig; each is decoded, segmented
# and matched in mcvolume exactly as it was live. One JSON record per frame
# set on stdout (or --output FILE).
#
#   pipelines/replay.sh [options] FILE.mkv RIG
#   pipelines/replay.sh --recorded FILE.mkv
#
# --recorded prints the records stored in the file's text track instead (the
# measurements made while recording), one JSON line each.
# Give the same mcvolume settings as the recording (--seed, --points,
# --measure) to get the same numbers: with them, the same frames give the
# same silhouettes and the same points, so the records are identical.
# Options:
#   --cameras N         video tracks to use (default 5)
#   --seed N            mcvolume seed (default 0)
#   --points N          points per measurement (default 100000)
#   --measure "PROPS"   extra mcvolume properties, e.g. "sampler=random bounds=paper"
#   --segment "PROPS"   extra silhouettesegment properties
#   --output FILE       write the JSON lines to FILE instead of stdout
set -euo pipefail
source "$(dirname -- "$(readlink -f -- "${BASH_SOURCE[0]}")")/common.sh"

mcv_flag --recorded recorded 1 0
mcv_option --cameras cameras 5
mcv_shared_options --seed --points --measure --segment --output
mcv_parse_options "$@"
set -- "${mcv_operands[@]}"
mcv_need_gst_launch

if [ "$recorded" -eq 1 ]; then
  [ $# -eq 1 ] || mcv_usage_error
  file="$1"
  mcv_need_file "recording" "$file"
  launch="filesrc location=$(mcv_q "$file") ! matroskademux name=d d.subtitle_0 ! queue ! fdsink fd=1"
  echo "gst-launch-1.0 -q $(mcv_show_launch "$launch")" >&2
  # matroskademux hands a UTF-8 text track out as Pango markup, with the
  # JSON's quotes escaped; undo that (&amp; last).
  mcv_launch_words "$launch"
  gst-launch-1.0 -q "${mcv_words[@]}" |
    sed -e 's/&quot;/"/g' -e "s/&apos;/'/g" -e "s/&#39;/'/g" -e 's/&lt;/</g' -e 's/&gt;/>/g' \
        -e 's/&amp;/\&/g' |
    if [ -n "$output" ]; then cat > "$output"; else cat; fi
  exit "${PIPESTATUS[0]}"
fi

[ $# -eq 2 ] || mcv_usage_error
file="$1"; rig="$2"
mcv_need_file "recording" "$file"
mcv_need_file "rig file" "$rig"

launch="filesrc location=$(mcv_q "$file") ! matroskademux name=d"
launch+=" mcvolume name=mcv rig=$(mcv_q "$rig") seed=$seed points=$points $measure_props ! $(mcv_records_sink)"
for ((n = 0; n < cameras; n++)); do
  # decodebin passes raw tracks through and decodes MJPEG (jpegdec, as live).
  mcv_camera_branch "$n" \
    "d.video_$n ! queue max-size-buffers=16 max-size-bytes=0 max-size-time=0 ! decodebin ! videoconvert"
done

mcv_exec_launch -q
