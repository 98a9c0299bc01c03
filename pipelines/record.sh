#!/usr/bin/env bash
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
#   --rig FILE          rig calibration (default: calibration/rig/default-rig.yml)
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
here="$(cd "$(dirname "$0")/.." && pwd)"

synthetic=0
rig=""
caps="image/jpeg,width=1280,height=720,framerate=30/1"
frames=-1
fps=10
format=BGR
seed=0
points=100000
latency=500000000
measure_props=""
segment_props=""
scene_props=""
output=""
while [ $# -gt 0 ]; do
  case "$1" in
    --synthetic) synthetic=1; shift ;;
    --rig) rig="$2"; shift 2 ;;
    --caps) caps="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --fps) fps="$2"; shift 2 ;;
    --format) format="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --points) points="$2"; shift 2 ;;
    --latency) latency="$2"; shift 2 ;;
    --measure) measure_props="$2"; shift 2 ;;
    --segment) segment_props="$2"; shift 2 ;;
    --scene) scene_props="$2"; shift 2 ;;
    --output) output="$2"; shift 2 ;;
    -h|--help) sed -n '2,35p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --) shift; break ;;
    -*) echo "record.sh: unknown option '$1'" >&2; exit 2 ;;
    *) break ;;
  esac
done
if [ $# -lt 1 ]; then
  echo "usage: record.sh [options] OUT.mkv DEVICE_0 DEVICE_1 [...]  |  record.sh [options] --synthetic OUT.mkv" >&2
  exit 2
fi
out="$1"; shift
if [ "$synthetic" -eq 1 ]; then
  [ $# -eq 0 ] || { echo "record.sh: --synthetic takes no devices" >&2; exit 2; }
  set -- 0 1 2 3 4
elif [ $# -lt 2 ]; then
  echo "record.sh: give at least two camera devices (or --synthetic)" >&2
  exit 2
fi
if [ -z "$rig" ]; then
  for candidate in "$here/calibration/rig/default-rig.yml" \
                   "$here/share/gst-mcvolume/rig/default-rig.yml" \
                   /usr/local/share/gst-mcvolume/rig/default-rig.yml \
                   /usr/share/gst-mcvolume/rig/default-rig.yml; do
    if [ -f "$candidate" ]; then rig="$candidate"; break; fi
  done
fi
[ -f "$rig" ] || { echo "record.sh: rig file '$rig' not found (give --rig FILE)" >&2; exit 1; }
command -v gst-launch-1.0 >/dev/null || { echo "record.sh: gst-launch-1.0 not found (install gstreamer1.0-tools)" >&2; exit 1; }

if [ -n "$output" ]; then sink="filesink location=$output"; else sink="fdsink fd=1"; fi
# The queues into the muxer hold whole frames for as long as the measurement
# of their set takes: the muxer interleaves by time and waits for the record
# track, and a full queue there would stall the tee and with it the
# segmentation branch that the record track waits for.
mux_queue="queue max-size-buffers=0 max-size-bytes=0 max-size-time=5000000000"
num_buffers=""
if [ "$frames" -ge 0 ]; then num_buffers="num-buffers=$frames"; fi

# Records go to the muxer's text track and to stdout. timecodescale=1 keeps
# every timestamp to the nanosecond (Matroska's default is 1 ms), so a replay
# sees exactly the times the live run matched its frame sets by.
launch="matroskamux name=mux timecodescale=1 ! filesink location=$out"
# gap-buffers: with trigger=per-object most sets give no record; an empty
# GAP buffer for each keeps the text track a track that matroskamux waits
# for, so the records of objects still in view at the end are written before
# the file is closed (a GAP event would make the track sparse).
launch+=" mcvolume name=mcv rig=$rig seed=$seed points=$points latency=$latency gap-buffers=true $measure_props"
launch+=" ! tee name=records records. ! $mux_queue ! mux.subtitle_0 records. ! queue ! $sink"
n=0
for dev in "$@"; do
  if [ "$synthetic" -eq 1 ]; then
    # Raw frames: lossless, and matroskamux stores them as V_UNCOMPRESSED.
    src="mcvscenesrc camera=$n rig=$rig is-live=true $num_buffers $scene_props ! video/x-raw,format=$format,framerate=$fps/1"
    decode="videoconvert"
  else
    src="v4l2src device=$dev do-timestamp=true $num_buffers ! $caps"
    decode="videoconvert"
    case "$caps" in image/jpeg*) decode="jpegdec ! videoconvert" ;; esac
  fi
  launch+=" $src ! tee name=cam$n"
  launch+=" cam$n. ! $mux_queue ! taginject tags=title=camera_$n ! mux.video_$n"
  launch+=" cam$n. ! queue ! $decode ! silhouettesegment $segment_props ! queue ! mcv.sink_$n"
  n=$((n + 1))
done

echo "gst-launch-1.0 -q -e $launch" >&2
# shellcheck disable=SC2086
exec gst-launch-1.0 -q -e $launch
