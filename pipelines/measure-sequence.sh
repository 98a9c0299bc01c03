#!/usr/bin/env bash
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
#   --points N          points per measurement (default 100000)
#   --segment "PROPS"   extra silhouettesegment properties, e.g. "open=7 close=7"
#   --measure "PROPS"   extra mcvolume properties, e.g. "combine=mean seed=3"
set -euo pipefail

framerate=10/1
start=0
frames=-1
backgrounds=""
masks=0
trigger=per-object
points=100000
segment_props=""
measure_props=""
while [ $# -gt 0 ]; do
  case "$1" in
    --framerate) framerate="$2"; shift 2 ;;
    --start) start="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --backgrounds) backgrounds="$2"; shift 2 ;;
    --masks) masks=1; shift ;;
    --trigger) trigger="$2"; shift 2 ;;
    --points) points="$2"; shift 2 ;;
    --segment) segment_props="$2"; shift 2 ;;
    --measure) measure_props="$2"; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --) shift; break ;;
    -*) echo "measure-sequence.sh: unknown option '$1'" >&2; exit 2 ;;
    *) break ;;
  esac
done
if [ $# -lt 3 ]; then
  echo "usage: measure-sequence.sh [options] RIG PATTERN_0 PATTERN_1 [PATTERN_2 ...]" >&2
  exit 2
fi
case "$framerate" in
  */*) ;;
  *) framerate="$framerate/1" ;;
esac
[[ "$framerate" =~ ^[1-9][0-9]*/[1-9][0-9]*$ ]] ||
  { echo "measure-sequence.sh: --framerate '$framerate' is not N or N/D (e.g. 10/1)" >&2; exit 2; }
[[ "$start" =~ ^[0-9]+$ ]] || { echo "measure-sequence.sh: --start '$start' is not a frame index" >&2; exit 2; }
case "$trigger" in
  per-object|every-set) ;;
  *) echo "measure-sequence.sh: --trigger must be per-object or every-set, not '$trigger'" >&2; exit 2 ;;
esac
rig="$1"; shift
[ -f "$rig" ] || { echo "measure-sequence.sh: rig file '$rig' not found" >&2; exit 1; }
command -v gst-launch-1.0 >/dev/null ||
  { echo "measure-sequence.sh: gst-launch-1.0 not found (install gstreamer1.0-tools)" >&2; exit 1; }
IFS=',' read -r -a bg <<< "$backgrounds"

num_buffers=""
if [ "$frames" -ge 0 ]; then num_buffers="num-buffers=$frames"; fi
launch="mcvolume name=mcv rig=$rig points=$points trigger=$trigger $measure_props ! fdsink fd=1"
n=0
for pattern in "$@"; do
  case "$pattern" in
    *%*d*) ;;
    *) echo "measure-sequence.sh: '$pattern' is not a printf pattern for numbered frames (e.g. cam$n/%05d.png)" >&2; exit 2 ;;
  esac
  # shellcheck disable=SC2059
  first="$(printf "$pattern" "$start")"
  [ -f "$first" ] || { echo "measure-sequence.sh: camera $n: first frame '$first' not found" >&2; exit 1; }
  case "$first" in
    *.png|*.PNG) caps="image/png,framerate=$framerate"; decode="pngdec" ;;
    *.jpg|*.jpeg|*.JPG|*.JPEG) caps="image/jpeg,framerate=$framerate"; decode="jpegdec" ;;
    *) echo "measure-sequence.sh: camera $n: '$first' is neither PNG nor JPEG" >&2; exit 1 ;;
  esac
  # multifilesrc stamps frame k (from --start) at k / framerate, so frame k
  # of every camera falls into one set.
  branch="multifilesrc location=$pattern start-index=$start index=$start $num_buffers caps=$caps"
  branch+=" ! $decode ! videoconvert"
  if [ "$masks" -eq 1 ]; then
    branch+=" ! video/x-raw,format=GRAY8"
  else
    seg="silhouettesegment $segment_props"
    if [ -n "${bg[$n]:-}" ]; then
      [ -f "${bg[$n]}" ] || { echo "measure-sequence.sh: background '${bg[$n]}' not found" >&2; exit 1; }
      seg+=" background=${bg[$n]}"
    fi
    branch+=" ! $seg"
  fi
  launch+=" $branch ! queue ! mcv.sink_$n"
  n=$((n + 1))
done

echo "gst-launch-1.0 -q $launch" >&2
# shellcheck disable=SC2086
exec gst-launch-1.0 -q $launch
