#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# Measures again from a recording made by record.sh: the file's video tracks,
# in order, are camera_0, camera_1, ... of the rig; each is decoded, segmented
# and matched in mcvolume exactly as it was live. One JSON record per frame
# set on stdout (or --output FILE).
#
#   pipelines/replay.sh [options] FILE.mkv [RIG]
#   pipelines/replay.sh --recorded FILE.mkv
#   pipelines/replay.sh --settings FILE.mkv
#
# A recording made by record.sh carries the settings it was measured with
# (mcvolume's seed, points and other properties, silhouettesegment's
# properties, the number of cameras, the software version, the lane and
# the calibration's hash) and its rig file. With FILE.mkv alone, the replay
# measures with those, and the same frames give the same silhouettes and
# the same points: the records are those of the recording. RIG (or --rig)
# and the options below override what was recorded; the script says on
# stderr where they differ from it. A file without settings (a recording
# that was killed before it was finished) needs RIG, and the options
# default as listed.
# --recorded prints the records stored in the file's text track instead (the
# measurements made while recording), one JSON line each; --settings prints
# the recorded settings, one NAME=VALUE line each.
# Options:
#   --rig FILE          rig calibration (default: the recorded rig)
#   --cameras N         video tracks to use (default: recorded, else 5)
#   --seed N            mcvolume seed (default: recorded, else 0)
#   --points N          points per measurement (default: recorded, else 100000)
#   --measure "PROPS"   extra mcvolume properties, e.g. "sampler=random bounds=paper"
#                       (default: recorded, else none)
#   --segment "PROPS"   extra silhouettesegment properties (default: recorded, else none)
#   --output FILE       write the JSON lines to FILE instead of stdout
set -euo pipefail
source "$(dirname -- "$(readlink -f -- "${BASH_SOURCE[0]}")")/common.sh"

mcv_flag --recorded recorded 1 0
mcv_flag --settings show_settings 1 0
# Options left unset (the value below) take the recorded setting.
unset_value=$'\x1e'
mcv_option --rig rig "$unset_value"
mcv_option --cameras cameras "$unset_value"
mcv_option --seed seed "$unset_value"
mcv_option --points points "$unset_value"
mcv_option --measure measure_props "$unset_value"
mcv_option --segment segment_props "$unset_value"
mcv_shared_options --output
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

[ $# -ge 1 ] && [ $# -le 2 ] || mcv_usage_error
file="$1"
mcv_need_file "recording" "$file"
if [ $# -eq 2 ]; then
  [ "$rig" = "$unset_value" ] || mcv_die 2 "give the rig once: as RIG or as --rig"
  rig="$2"
fi
settings_dir="$(mktemp -d)"
trap 'rm -rf "$settings_dir"' EXIT
have_settings=0
if mcv_read_settings "$file" "$settings_dir"; then have_settings=1; fi

if [ "$show_settings" -eq 1 ]; then
  [ $# -eq 1 ] || mcv_usage_error
  [ "$have_settings" -eq 1 ] || mcv_die 1 "$file holds no recorded settings"
  for name in "${mcv_setting_names[@]}"; do
    var="recorded_$name"
    echo "$name=${!var-}"
  done
  exit 0
fi

# setting VARIABLE NAME OPTION DEFAULT: the option's value when it was given
# (saying so when it differs from the recording), else the recorded
# setting NAME, else DEFAULT.
setting() {
  local var="$1" name="$2" option="$3" default="$4" recorded_var="recorded_$2"
  if [ "${!var}" = "$unset_value" ]; then
    if [ "$have_settings" -eq 1 ]; then
      printf -v "$var" '%s' "${!recorded_var-}"
    else
      printf -v "$var" '%s' "$default"
    fi
  elif [ "$have_settings" -eq 1 ] && [ "${!var}" != "${!recorded_var-}" ]; then
    echo "replay: $option \"${!var}\" differs from the recorded \"${!recorded_var-}\": the records will differ from the recording's" >&2
  fi
}
setting cameras CAMERAS --cameras 5
setting seed SEED --seed 0
setting points POINTS --points 100000
setting measure_props MEASURE --measure ""
setting segment_props SEGMENT --segment ""
if [ "$rig" = "$unset_value" ]; then
  [ "$have_settings" -eq 1 ] ||
    mcv_die 2 "$file holds no recorded settings and rig (a recording not finished, or made before record.sh wrote them): give RIG"
  rig="$recorded_rig_file"
elif [ "$have_settings" -eq 1 ] && ! cmp -s "$rig" "$recorded_rig_file"; then
  echo "replay: the rig $rig differs from the one recorded ($recorded_RIG): the records will differ from the recording's" >&2
fi
mcv_need_file "rig file" "$rig"

launch="filesrc location=$(mcv_q "$file") ! matroskademux name=d"
launch+=" mcvolume name=mcv rig=$(mcv_q "$rig") seed=$seed points=$points $measure_props ! $(mcv_records_sink)"
for ((n = 0; n < cameras; n++)); do
  # decodebin passes raw tracks through and decodes MJPEG (jpegdec, as live).
  mcv_camera_branch "$n" \
    "d.video_$n ! queue max-size-buffers=16 max-size-bytes=0 max-size-time=0 ! decodebin ! videoconvert"
done

mcv_run_launch -q
