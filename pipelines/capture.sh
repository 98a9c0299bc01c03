#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# Collect chessboard images for mcv-calibrate from a live camera: shows the
# camera and saves a frame every N seconds (default), or on every Enter key
# press with --key. Prints its gst-launch line before running it.
#
#   pipelines/capture.sh --device /dev/video0 --out captures/cam0 --every 2
#   pipelines/capture.sh --device /dev/video1 --out captures/cam1 --key
#   pipelines/capture.sh --device /dev/video0 --out captures/cam0 --key --name belt
#
# Frames are saved as OUT/board_00000.png, board_00001.png, ... (--name sets
# the prefix; use --name belt --key and keep one frame for the belt view,
# renamed belt.png). Move the board between saves: tilt it up to about 45
# degrees, near the corners of the view, the whole board in view each time.
# Options:
#   --device DEV     v4l2 device (default /dev/video0)
#   --out DIR        folder for the frames (default captures/cam0)
#   --every SECONDS  save one frame every SECONDS (default 2)
#   --key            save a frame each time Enter is pressed instead (q + Enter quits)
#   --name PREFIX    file name prefix (default board)
#   --size WxH       capture size (default 1280x720)
#   --no-display     do not show the camera (headless machines)
#   --source ELEMS   a gst-launch source instead of v4l2src (e.g. for testing:
#                    'videotestsrc pattern=checkers-8 num-buffers=90')
set -eu
source "$(dirname -- "$(readlink -f -- "${BASH_SOURCE[0]}")")/common.sh"

mcv_option --device device /dev/video0
mcv_option --out out captures/cam0
mcv_option --every every 2
mcv_flag --key mode key interval
mcv_option --name name board
mcv_option --size size 1280x720
mcv_flag --no-display sink fakesink autovideosink
mcv_option --source source
mcv_usage_on_error=1
mcv_parse_options --no-operands "$@"
width=${size%x*}
height=${size#*x}

case "$every" in
  ''|*[!0-9.]*|0|0.0) mcv_die 2 "--every needs a positive number of seconds" ;;
esac
mcv_need_gst_launch
mkdir -p "$out"

if [ -z "$source" ]; then
  [ -e "$device" ] || mcv_die 1 "no camera at $device"
  source="v4l2src device=$device"
fi
caps="video/x-raw,width=$width,height=$height"

if [ "$mode" = interval ]; then
  # The saving branch drops to one frame per SECONDS with videorate; the
  # display branch shows every frame. Nothing else to do but wait.
  rate="1/$every"
  case "$every" in *.*) rate="$(awk "BEGIN{printf \"%d/1000\", 1000/$every}")" ;; esac
  line="$source ! videoconvert ! videoscale ! $caps ! tee name=t \
t. ! queue ! videoconvert ! $sink sync=false \
t. ! queue leaky=downstream max-size-buffers=2 ! videorate drop-only=true ! video/x-raw,framerate=$rate ! videoconvert ! pngenc ! multifilesink location=$(mcv_q "$out/${name}_%05d.png")"
  echo "gst-launch-1.0 -e $(mcv_show_launch "$line")"
  mcv_launch_words "$line"
  exec gst-launch-1.0 -e "${mcv_words[@]}"
fi

# --key: a valve in front of the file sink, opened for one frame per Enter.
# gst-launch cannot change a property from outside, so the saving branch
# keeps only the newest frame in a one-buffer queue and a small loop copies
# it on each key press.
tmp=$(mktemp -d)
trap 'kill $pid 2>/dev/null; rm -rf "$tmp"' EXIT INT TERM
line="$source ! videoconvert ! videoscale ! $caps ! tee name=t \
t. ! queue ! videoconvert ! $sink sync=false \
t. ! queue leaky=downstream max-size-buffers=1 ! videorate drop-only=true ! video/x-raw,framerate=5/1 ! videoconvert ! pngenc ! multifilesink location=$(mcv_q "$tmp/latest_%05d.png") max-files=10"
echo "gst-launch-1.0 -e $(mcv_show_launch "$line")"
mcv_launch_words "$line"
gst-launch-1.0 -e "${mcv_words[@]}" &
pid=$!
n=0
while [ -e "$out/${name}_$(printf %05d $n).png" ]; do n=$((n + 1)); done
echo "Enter saves a frame to $out, q + Enter quits"
while read -r key; do
  [ "$key" = q ] && break
  # shellcheck disable=SC2012  # the names are gst-launch's latest_NNNNN.png
  latest=$(ls "$tmp"/latest_*.png 2>/dev/null | sort | tail -n 2 | head -n 1)
  if [ -z "$latest" ]; then echo "no frame yet"; continue; fi
  file="$out/${name}_$(printf %05d $n).png"
  # The newest file may still be being written; the one before it is
  # complete and is not deleted for several more frames.
  cp "$latest" "$file" && echo "saved $file"
  n=$((n + 1))
  kill -0 $pid 2>/dev/null || break
done
