#!/usr/bin/env bash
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

masks=0
backgrounds=""
points=100000
segment_props=""
measure_props=""
while [ $# -gt 0 ]; do
  case "$1" in
    --masks) masks=1; shift ;;
    --backgrounds) backgrounds="$2"; shift 2 ;;
    --points) points="$2"; shift 2 ;;
    --segment) segment_props="$2"; shift 2 ;;
    --measure) measure_props="$2"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    --) shift; break ;;
    -*) echo "measure-images.sh: unknown option '$1'" >&2; exit 2 ;;
    *) break ;;
  esac
done
if [ $# -lt 3 ]; then
  echo "usage: measure-images.sh [options] RIG IMAGE_0 IMAGE_1 [IMAGE_2 ...]" >&2
  exit 2
fi
rig="$1"; shift
[ -f "$rig" ] || { echo "measure-images.sh: rig file '$rig' not found" >&2; exit 1; }
IFS=',' read -r -a bg <<< "$backgrounds"

launch="mcvolume name=mcv rig=$rig points=$points $measure_props ! fdsink fd=1"
n=0
for img in "$@"; do
  [ -f "$img" ] || { echo "measure-images.sh: image '$img' not found" >&2; exit 1; }
  branch="filesrc location=$img ! decodebin ! videoconvert"
  if [ "$masks" -eq 1 ]; then
    branch+=" ! video/x-raw,format=GRAY8"
  else
    seg="silhouettesegment $segment_props"
    if [ -n "${bg[$n]:-}" ]; then seg+=" background=${bg[$n]}"; fi
    branch+=" ! $seg"
  fi
  launch+=" $branch ! imagefreeze num-buffers=1 ! mcv.sink_$n"
  n=$((n + 1))
done

echo "gst-launch-1.0 -q $launch" >&2
exec gst-launch-1.0 -q $launch
