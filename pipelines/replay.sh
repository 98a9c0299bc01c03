#!/usr/bin/env bash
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

recorded=0
cameras=5
seed=0
points=100000
measure_props=""
segment_props=""
output=""
while [ $# -gt 0 ]; do
  case "$1" in
    --recorded) recorded=1; shift ;;
    --cameras) cameras="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --points) points="$2"; shift 2 ;;
    --measure) measure_props="$2"; shift 2 ;;
    --segment) segment_props="$2"; shift 2 ;;
    --output) output="$2"; shift 2 ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --) shift; break ;;
    -*) echo "replay.sh: unknown option '$1'" >&2; exit 2 ;;
    *) break ;;
  esac
done
command -v gst-launch-1.0 >/dev/null || { echo "replay.sh: gst-launch-1.0 not found (install gstreamer1.0-tools)" >&2; exit 1; }

if [ "$recorded" -eq 1 ]; then
  [ $# -eq 1 ] || { echo "usage: replay.sh --recorded FILE.mkv" >&2; exit 2; }
  file="$1"
  [ -f "$file" ] || { echo "replay.sh: recording '$file' not found" >&2; exit 1; }
  launch="filesrc location=$file ! matroskademux name=d d.subtitle_0 ! queue ! fdsink fd=1"
  echo "gst-launch-1.0 -q $launch" >&2
  # matroskademux hands a UTF-8 text track out as Pango markup, with the
  # JSON's quotes escaped; undo that (&amp; last).
  # shellcheck disable=SC2086
  gst-launch-1.0 -q $launch |
    sed -e 's/&quot;/"/g' -e "s/&apos;/'/g" -e "s/&#39;/'/g" -e 's/&lt;/</g' -e 's/&gt;/>/g' \
        -e 's/&amp;/\&/g' |
    if [ -n "$output" ]; then cat > "$output"; else cat; fi
  exit "${PIPESTATUS[0]}"
fi

if [ $# -ne 2 ]; then
  echo "usage: replay.sh [options] FILE.mkv RIG  |  replay.sh --recorded FILE.mkv" >&2
  exit 2
fi
file="$1"; rig="$2"
[ -f "$file" ] || { echo "replay.sh: recording '$file' not found" >&2; exit 1; }
[ -f "$rig" ] || { echo "replay.sh: rig file '$rig' not found" >&2; exit 1; }

if [ -n "$output" ]; then sink="filesink location=$output"; else sink="fdsink fd=1"; fi
launch="filesrc location=$file ! matroskademux name=d"
launch+=" mcvolume name=mcv rig=$rig seed=$seed points=$points $measure_props ! $sink"
for ((n = 0; n < cameras; n++)); do
  # decodebin passes raw tracks through and decodes MJPEG (jpegdec, as live).
  launch+=" d.video_$n ! queue max-size-buffers=16 max-size-bytes=0 max-size-time=0"
  launch+=" ! decodebin ! videoconvert ! silhouettesegment $segment_props ! mcv.sink_$n"
done

echo "gst-launch-1.0 -q $launch" >&2
# shellcheck disable=SC2086
exec gst-launch-1.0 -q $launch
