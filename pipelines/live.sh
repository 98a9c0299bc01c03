#!/usr/bin/env bash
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

caps="image/jpeg,width=1280,height=720,framerate=30/1"
backgrounds=""
learn=0
latency=33000000
points=100000
output=""
while [ $# -gt 0 ]; do
  case "$1" in
    --caps) caps="$2"; shift 2 ;;
    --backgrounds) backgrounds="$2"; shift 2 ;;
    --learn-background) learn="$2"; shift 2 ;;
    --latency) latency="$2"; shift 2 ;;
    --points) points="$2"; shift 2 ;;
    --output) output="$2"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    -*) echo "live.sh: unknown option '$1'" >&2; exit 2 ;;
    *) break ;;
  esac
done
if [ $# -lt 3 ]; then
  echo "usage: live.sh [options] RIG DEVICE_0 DEVICE_1 [DEVICE_2 ...]" >&2
  exit 2
fi
rig="$1"; shift
[ -f "$rig" ] || { echo "live.sh: rig file '$rig' not found" >&2; exit 1; }
IFS=',' read -r -a bg <<< "$backgrounds"

if [ -n "$output" ]; then sink="filesink location=$output"; else sink="fdsink fd=1"; fi
launch="mcvolume name=mcv rig=$rig points=$points latency=$latency ! $sink"
n=0
for dev in "$@"; do
  decode="videoconvert"
  case "$caps" in image/jpeg*) decode="jpegdec ! videoconvert" ;; esac
  seg="silhouettesegment"
  if [ -n "${bg[$n]:-}" ]; then seg+=" background=${bg[$n]}"; fi
  if [ "$learn" -gt 0 ]; then seg+=" learn-background=$learn"; fi
  launch+=" v4l2src device=$dev do-timestamp=true ! $caps ! $decode ! $seg ! queue max-size-buffers=2 leaky=downstream ! mcv.sink_$n"
  n=$((n + 1))
done

echo "gst-launch-1.0 -e $launch" >&2
exec gst-launch-1.0 -q -e $launch
