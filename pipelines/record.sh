#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# Records what the cameras saw next to what was measured: every camera is
# teed BEFORE segmentation into one Matroska file that holds the camera
# streams as delivered (MJPEG as it comes from the camera, raw frames
# uncompressed) and the measurement records as a timed text track, while the
# records also go to stdout (or --output FILE). Replay it with replay.sh.
#
#   pipelines/record.sh [options] OUT.mkv DEVICE_0 DEVICE_1 [DEVICE_2 ...]
#   pipelines/record.sh [options] --synthetic OUT.mkv
#
# DEVICE_N (e.g. /dev/video0) is camera_N of the rig file. --synthetic
# records five live mcvscenesrc cameras instead (the paper's ball; for
# testing without cameras). Ctrl-C (SIGINT) ends the recording cleanly:
# gst-launch runs with -e, so the interrupt sends end-of-stream and the file
# is finalized (index, durations) before the script exits.
# Options:
#   --rig FILE          rig calibration (default: the sample rig beside the script,
#                       calibration/rig/default-rig.yml in the source tree,
#                       share/gst-mcvolume/rig/default-rig.yml when installed)
#   --caps CAPS         camera caps (default image/jpeg,width=1280,height=720,framerate=30/1;
#                       raw cameras: video/x-raw,format=YUY2,width=1280,height=720,framerate=30/1)
#   --frames N          stop after N frames per camera (default: until Ctrl-C)
#   --fps N             synthetic frame rate (default 10: frame times are whole
#                       milliseconds, which Matroska stores exactly)
#   --format F          synthetic pixel format: BGR (default), RGB, GRAY8 or I420,
#                       stored uncompressed
#   --scene "PROPS"     extra mcvscenesrc properties for --synthetic, e.g. a moving
#                       belt: "belt-speed=400 count=2 spacing=200"
#   --seed N            mcvolume seed (default 0)
#   --points N          points per measurement (default 100000)
#   --latency NS        extra mcvolume latency in ns (default 500000000): how long a
#                       set waits for a slow camera. A set measured without a
#                       late view cannot be reproduced by a replay, which always
#                       waits for every view; a recording can afford to wait.
#   --measure "PROPS"   extra mcvolume properties, e.g. "sampler=random bounds=paper"
#   --segment "PROPS"   extra silhouettesegment properties
#   --output FILE       write the JSON lines to FILE instead of stdout
set -euo pipefail
source "$(dirname -- "$(readlink -f -- "${BASH_SOURCE[0]}")")/common.sh"

mcv_flag --synthetic synthetic 1 0
mcv_option --rig rig
mcv_shared_options --caps
mcv_option --frames frames -1
mcv_option --fps fps 10
mcv_option --format format BGR
mcv_option --scene scene_props
mcv_shared_options --seed --points
mcv_option --latency latency 500000000
mcv_shared_options --measure --segment --output
mcv_parse_options --operands 1 "$@"
set -- "${mcv_operands[@]}"
out="$1"; shift
if [ "$synthetic" -eq 1 ]; then
  [ $# -eq 0 ] || mcv_die 2 "--synthetic takes no devices"
  set -- 0 1 2 3 4
elif [ $# -lt 2 ]; then
  mcv_die 2 "give at least two camera devices (or --synthetic)"
fi
mcv_rig_or_sample
mcv_need_gst_launch

# The queues into the muxer hold whole frames for as long as the measurement
# of their set takes: the muxer interleaves by time and waits for the record
# track, and a full queue there would stall the tee and with it the
# segmentation branch that the record track waits for.
mux_queue="queue max-size-buffers=0 max-size-bytes=0 max-size-time=5000000000"
num_buffers="$(mcv_num_buffers "$frames")"

# Records go to the muxer's text track and to stdout. timecodescale=1 keeps
# every timestamp to the nanosecond (Matroska's default is 1 ms), so a replay
# sees exactly the times the live run matched its frame sets by.
launch="matroskamux name=mux timecodescale=1 ! filesink location=$(mcv_q "$out")"
# gap-buffers: with trigger=per-object most sets give no record; an empty
# GAP buffer for each keeps the text track a track that matroskamux waits
# for, so the records of objects still in view at the end are written before
# the file is closed (a GAP event would make the track sparse).
launch+=" mcvolume name=mcv rig=$(mcv_q "$rig") seed=$seed points=$points latency=$latency gap-buffers=true $measure_props"
launch+=" ! tee name=records records. ! $mux_queue ! mux.subtitle_0 records. ! queue ! $(mcv_records_sink)"
n=0
for dev in "$@"; do
  if [ "$synthetic" -eq 1 ]; then
    # Raw frames: lossless, and matroskamux stores them as V_UNCOMPRESSED.
    src="mcvscenesrc camera=$n rig=$(mcv_q "$rig") is-live=true $num_buffers $scene_props ! video/x-raw,format=$format,framerate=$fps/1"
    decode="videoconvert"
  else
    src="v4l2src device=$dev do-timestamp=true $num_buffers ! $caps"
    decode="$(mcv_decoder "$caps")"
  fi
  # The camera as delivered into the file, and decoded into the measurement.
  mcv_camera_branch "$n" \
    "$src ! tee name=cam$n cam$n. ! $mux_queue ! taginject tags=title=camera_$n ! mux.video_$n cam$n. ! queue ! $decode" \
    "queue"
  n=$((n + 1))
done

mcv_run_launch -q -e || exit $?

# What a replay needs, into the file: the settings as tags, the rig as an
# attachment (replay.sh FILE.mkv then needs nothing else). The lane and the
# calibration's hash are those of the first record, when there is one.
first_record="$(bash "$mcv_dir/replay.sh" --recorded "$out" 2>/dev/null | head -n 1)" || true
record_field() {  # record_field NAME: the string field NAME of the first record
  [[ $first_record =~ \"$1\":\"([^\"]*)\" ]] && printf '%s' "${BASH_REMATCH[1]}"
}
setting_SOFTWARE="$(gst-inspect-1.0 mcvolume 2>/dev/null | sed -n 's/^ *Version *//p' | head -n 1)"
setting_CAMERAS=$n
setting_SEED=$seed
setting_POINTS=$points
setting_LANE="$(record_field lane || true)"
setting_MEASURE="$measure_props"
setting_SEGMENT="$segment_props"
setting_CALIBRATION="$(record_field calibration || true)"
setting_RIG="${rig##*/}"
mcv_write_settings "$out" "$rig"
