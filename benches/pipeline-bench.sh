#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Pipeline benchmark: five 1280x720 views through silhouettesegment and
# mcvolume (fakesink sync=false, so as fast as the machine goes), from
#   (a) raw frames from memory: mcvscenesrc renders each camera's view of the
#       paper's ball once and pushes the same frame again and again;
#   (b) MJPEG: each view JPEG-encoded once to a file, then
#       multifilesrc ! jpegdec per camera (what a USB webcam's MJPEG gives);
#   (c) the same as (b) with our two elements replaced by fakesink: the cost
#       of decoding alone, measured in the same run;
#   (d) what a real line runs: realistic frames (grey belt, soft shadows,
#       dark undersides; rendered once) in a camera's YUV format (I420, or
#       --format), each silhouettesegment with the empty belt as its
#       reference (background=, the shadow-aware difference).
# Each case runs twice, with SHORT and LONG frame sets; the difference
# cancels start-up (plugin loading, rendering, the first frames), so
#   sets/s = (LONG - SHORT) / (wall_LONG - wall_SHORT)
#   CPU ms per set = (cpu_LONG - cpu_SHORT) / (LONG - SHORT)  (user + sys)
# and the peak RSS of both runs (/usr/bin/time -f %M): equal peaks for SHORT
# and LONG sets mean memory stays flat over a long run.
#
#   benches/pipeline-bench.sh [BUILD_DIR] [--points N] [--short N] [--long N]
#                             [--format FMT] [--cases "a b c d"]
#
# BUILD_DIR defaults to build; the plugin is taken from BUILD_DIR/plugins.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="$here/build"
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then build="$(cd "$1" && pwd)"; shift; fi
points=100000
short=20
long=320
format=I420
cases="a b c d"
while [ $# -gt 0 ]; do
  case "$1" in
    --points) points="$2"; shift 2 ;;
    --short) short="$2"; shift 2 ;;
    --long) long="$2"; shift 2 ;;
    --format) format="$2"; shift 2 ;;
    --cases) cases="$2"; shift 2 ;;
    -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
    *) echo "pipeline-bench.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -f "$build/plugins/libgstmcvolume.so" ] || ls "$build"/plugins/*.so >/dev/null 2>&1 || {
  echo "pipeline-bench.sh: no plugin in $build/plugins (build first)" >&2; exit 1; }
export GST_PLUGIN_PATH_1_0="$build/plugins"
export GST_REGISTRY_1_0="$build/benches/pipeline-bench-registry.bin"
rig="$here/calibration/rig/default-rig.yml"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# The JPEG files, once (simple style, as mcvscenesrc renders by default).
for cam in 0 1 2 3 4; do
  gst-launch-1.0 -q mcvscenesrc camera=$cam num-buffers=1 ! videoconvert ! \
    jpegenc quality=90 ! filesink location="$tmp/cam$cam.jpg"
done
# The empty belt of the realistic scene, once per camera, for (d).
case " $cases " in *" d "*)
  for cam in 0 1 2 3 4; do
    gst-launch-1.0 -q mcvscenesrc camera=$cam style=realistic output=background num-buffers=1 ! \
      videoconvert ! pngenc ! filesink location="$tmp/empty$cam.png"
  done ;;
esac

jpeg_src() {  # cam frames
  echo "multifilesrc location=$tmp/cam$1.jpg loop=true num-buffers=$2 caps=image/jpeg,framerate=30/1 ! jpegdec"
}
# The camera branches of (a), (b) and (d): camera, frames -> up to the mask.
branch_a() { echo "mcvscenesrc camera=$1 num-buffers=$2 ! silhouettesegment"; }
branch_b() { echo "$(jpeg_src "$1" "$2") ! silhouettesegment"; }
branch_d() {
  echo "mcvscenesrc camera=$1 style=realistic num-buffers=$2 ! video/x-raw,format=$format" \
    "! silhouettesegment background=$tmp/empty$1.png"
}
# mcvolume into fakesink, fed by the five branches: measured BRANCH FRAMES.
measured() {
  local l="mcvolume name=mcv rig=$rig points=$points ! fakesink sync=false"
  for cam in 0 1 2 3 4; do l+=" $("$1" $cam "$2") ! mcv.sink_$cam"; done
  echo "$l"
}
launch_a() { measured branch_a "$1"; }  # frames
launch_b() { measured branch_b "$1"; }
launch_d() { measured branch_d "$1"; }
launch_c() {
  local l=""
  for cam in 0 1 2 3 4; do l+=" $(jpeg_src $cam "$1") ! fakesink sync=false"; done
  echo "$l"
}

# run CASE FRAMES -> "wall user sys maxrss_kb"
run() {
  local line
  line="$(launch_$1 "$2")"
  /usr/bin/time -f "%e %U %S %M" -o "$tmp/time" gst-launch-1.0 -q $line > "$tmp/out" 2> "$tmp/err" || {
    echo "pipeline-bench.sh: case $1 failed:" >&2; cat "$tmp/err" >&2; exit 1; }
  cat "$tmp/time"
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "points per measurement: $points; frame sets: $short and $long"
printf '%-34s %9s %12s %20s\n' case "sets/s" "cpu ms/set" "peak RSS MB short/long"
declare -A rate
for c in $cases; do
  read -r ws us ss rss_short < <(run $c "$short")
  read -r wl ul sl rss < <(run $c "$long")
  sets=$((long - short))
  r="$(awk -v n=$sets -v a="$ws" -v b="$wl" 'BEGIN { printf "%.1f", n / (b - a) }')"
  cpu="$(awk -v n=$sets -v a="$us" -v b="$ss" -v c="$ul" -v d="$sl" 'BEGIN { printf "%.2f", 1000 * ((c + d) - (a + b)) / n }')"
  rate[$c]="$r"
  case $c in
    a) name="(a) raw frames, segment+measure" ;;
    b) name="(b) MJPEG decode, segment+measure" ;;
    c) name="(c) MJPEG decode only" ;;
    d) name="(d) realistic $format, vs empty belt" ;;
  esac
  printf '%-34s %9s %12s %20s\n' "$name" "$r" "$cpu" \
    "$(awk -v s="$rss_short" -v k="$rss" 'BEGIN { printf "%.0f / %.0f", s / 1024, k / 1024 }')"
  echo "$c $r $cpu $rss" >> "$tmp/results"
done
# What (d) measures, against the same measurement on the exact silhouettes
# (mcvscenesrc output=mask): the segmentation's share of the error.
case " $cases " in *" d "*)
  volume() { gst-launch-1.0 -q $1 | head -1 | sed 's/^{"volume":\([0-9.]*\).*/\1/'; }
  exact="mcvolume name=mcv rig=$rig points=$points ! fdsink fd=1"
  for cam in 0 1 2 3 4; do exact+=" mcvscenesrc camera=$cam output=mask num-buffers=1 ! mcv.sink_$cam"; done
  vd="$(volume "$(launch_d 1 | sed 's/fakesink sync=false/fdsink fd=1/')")"
  ve="$(volume "$exact")"
  awk -v d="$vd" -v e="$ve" -v f="$format" 'BEGIN {
    printf "(d) volume %.2f cm^3 from realistic %s frames, %.2f cm^3 from the exact masks (%+.2f %%)\n",
      d, f, e, 100 * (d - e) / e }' ;;
esac
awk '{ cpu[$1] = $3 } END { if (!("b" in cpu) || !("c" in cpu)) exit; printf "CPU per set, (b) / (c): %.2f (our elements add %.2f ms per set of five frames)\n", cpu["b"] / cpu["c"], cpu["b"] - cpu["c"] }' "$tmp/results"
echo "gst-launch-1.0 $(launch_b N)" | sed "s|$tmp|TMP|g"
