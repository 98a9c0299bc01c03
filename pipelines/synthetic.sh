#!/usr/bin/env bash
# The synthetic five-camera demo: mcvscenesrc renders the paper's ball
# (r = 36.8 mm, 208.75 cm^3) from each camera of the default rig, each view
# goes through silhouettesegment, and mcvolume measures it.
#
#   pipelines/synthetic.sh [--points N] [--frames N] [--sampler sobol|random]
#                          [--bounds tight|paper] [--rig FILE] [--radius MM]
#
# Prints the gst-launch line, then one line per measurement and the true
# volume beside it. Needs the plugin on GST_PLUGIN_PATH_1_0 (or installed).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"

points=100000
frames=1
sampler=sobol
bounds=tight
radius=36.8
rig=""
while [ $# -gt 0 ]; do
  case "$1" in
    --points) points="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --sampler) sampler="$2"; shift 2 ;;
    --bounds) bounds="$2"; shift 2 ;;
    --rig) rig="$2"; shift 2 ;;
    --radius) radius="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "synthetic.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done

if [ -z "$rig" ]; then
  for candidate in "$here/calibration/rig/default-rig.yml" \
                   "$here/share/gst-mcvolume/rig/default-rig.yml" \
                   /usr/local/share/gst-mcvolume/rig/default-rig.yml \
                   /usr/share/gst-mcvolume/rig/default-rig.yml; do
    if [ -f "$candidate" ]; then rig="$candidate"; break; fi
  done
fi
[ -f "$rig" ] || { echo "synthetic.sh: rig file not found (give --rig FILE)" >&2; exit 1; }

launch="mcvolume name=mcv rig=$rig points=$points sampler=$sampler bounds=$bounds ! fdsink fd=1"
for cam in 0 1 2 3 4; do
  launch+=" mcvscenesrc camera=$cam radius=$radius num-buffers=$frames ! silhouettesegment ! mcv.sink_$cam"
done

echo "gst-launch-1.0 -q $launch" >&2
out="$(gst-launch-1.0 -q $launch)"
echo "$out"

true_cm3="$(awk -v r="$radius" 'BEGIN { printf "%.2f", 4.0 / 3.0 * 3.14159265358979 * r * r * r / 1000.0 }')"
echo "$out" | while IFS= read -r line; do
  [ -n "$line" ] || continue
  vol="$(printf '%s' "$line" | sed -n 's/.*"volume":\([-0-9.eE+]*\).*/\1/p')"
  se="$(printf '%s' "$line" | sed -n 's/.*"stderr":\([-0-9.eE+]*\).*/\1/p')"
  printf 'measured volume: %.2f cm^3 +- %.3f cm^3 (standard error)   true volume: %s cm^3 (sphere, r = %s mm)\n' \
    "$vol" "$se" "$true_cm3" "$radius"
done
