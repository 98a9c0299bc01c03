#!/bin/sh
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
set -eu

device=/dev/video0
out=captures/cam0
every=2
mode=interval
name=board
width=1280
height=720
source=""
sink=autovideosink

usage() {
  sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'
  cat <<USAGE
options:
  --device DEV     v4l2 device (default /dev/video0)
  --out DIR        folder for the frames (default captures/cam0)
  --every SECONDS  save one frame every SECONDS (default 2)
  --key            save a frame each time Enter is pressed instead (q + Enter quits)
  --name PREFIX    file name prefix (default board)
  --size WxH       capture size (default 1280x720)
  --no-display     do not show the camera (headless machines)
  --source ELEMS   a gst-launch source instead of v4l2src (e.g. for testing:
                   'videotestsrc pattern=checkers-8 num-buffers=90')
USAGE
}

while [ $# -gt 0 ]; do
  case "$1" in
    --device) device=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --every) every=$2; shift 2 ;;
    --key) mode=key; shift ;;
    --name) name=$2; shift 2 ;;
    --size) width=${2%x*}; height=${2#*x}; shift 2 ;;
    --source) source=$2; shift 2 ;;
    --no-display) sink=fakesink; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "capture.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

case "$every" in
  ''|*[!0-9.]*|0|0.0) echo "capture.sh: --every needs a positive number of seconds" >&2; exit 2 ;;
esac
command -v gst-launch-1.0 >/dev/null || { echo "capture.sh: gst-launch-1.0 not found (install gstreamer1.0-tools)" >&2; exit 1; }
mkdir -p "$out"

if [ -z "$source" ]; then
  if [ ! -e "$device" ]; then echo "capture.sh: no camera at $device" >&2; exit 1; fi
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
t. ! queue leaky=downstream max-size-buffers=2 ! videorate drop-only=true ! video/x-raw,framerate=$rate ! videoconvert ! pngenc ! multifilesink location=$out/${name}_%05d.png"
  echo "gst-launch-1.0 -e $line"
  # shellcheck disable=SC2086
  exec gst-launch-1.0 -e $line
fi

# --key: a valve in front of the file sink, opened for one frame per Enter.
# gst-launch cannot change a property from outside, so the saving branch
# keeps only the newest frame in a one-buffer queue and a small loop copies
# it on each key press.
tmp=$(mktemp -d)
trap 'kill $pid 2>/dev/null; rm -rf "$tmp"' EXIT INT TERM
line="$source ! videoconvert ! videoscale ! $caps ! tee name=t \
t. ! queue ! videoconvert ! $sink sync=false \
t. ! queue leaky=downstream max-size-buffers=1 ! videorate drop-only=true ! video/x-raw,framerate=5/1 ! videoconvert ! pngenc ! multifilesink location=$tmp/latest_%05d.png max-files=10"
echo "gst-launch-1.0 -e $line"
# shellcheck disable=SC2086
gst-launch-1.0 -e $line &
pid=$!
n=0
while [ -e "$out/${name}_$(printf %05d $n).png" ]; do n=$((n + 1)); done
echo "Enter saves a frame to $out, q + Enter quits"
while read -r key; do
  [ "$key" = q ] && break
  latest=$(ls "$tmp"/latest_*.png 2>/dev/null | sort | tail -n 2 | head -n 1)
  if [ -z "$latest" ]; then echo "no frame yet"; continue; fi
  file="$out/${name}_$(printf %05d $n).png"
  # The newest file may still be being written; the one before it is
  # complete and is not deleted for several more frames.
  cp "$latest" "$file" && echo "saved $file"
  n=$((n + 1))
  kill -0 $pid 2>/dev/null || break
done
