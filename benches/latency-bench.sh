#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Capture-to-record latency of a live rig: five live mcvscenesrc at 30 fps
# (is-live=true, 1280x720), each through silhouettesegment (raw) or through
# jpegenc ! jpegdec ! videoconvert first (jpeg, what an MJPEG camera adds),
# into mcvolume and a record sink (fakesink sync=false, named records).
# GStreamer's latency tracer times every buffer from the source's push to
# the record sink, and each element on the way; this prints the median, the
# 95th percentile and the largest of each, and mcvolume's answer to the
# LATENCY query (what it declares).
#
#   benches/latency-bench.sh [BUILD_DIR] [--frames N] [--cases "raw jpeg"]
#
# BUILD_DIR defaults to build; the plugin is taken from BUILD_DIR/plugins.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="$here/build"
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then build="$(cd "$1" && pwd)"; shift; fi
frames=300
cases="raw jpeg"
while [ $# -gt 0 ]; do
  case "$1" in
    --frames) frames=$2; shift 2 ;;
    --cases) cases=$2; shift 2 ;;
    -h|--help) sed -n '4,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "latency-bench: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
export GST_PLUGIN_PATH_1_0="$build/plugins${GST_PLUGIN_PATH_1_0:+:$GST_PLUGIN_PATH_1_0}"
rig="$here/calibration/rig/default-rig.yml"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for mode in $cases; do
  case "$mode" in
    raw) mid="silhouettesegment" ;;
    jpeg) mid="jpegenc ! jpegdec ! videoconvert ! silhouettesegment" ;;
    *) echo "latency-bench: unknown case '$mode' (raw, jpeg)" >&2; exit 2 ;;
  esac
  line="mcvolume name=m rig=$rig ! fakesink name=records sync=false"
  for c in 0 1 2 3 4; do
    line="$line mcvscenesrc camera=$c is-live=true num-buffers=$frames ! video/x-raw,framerate=30/1 ! $mid ! m.sink_$c"
  done
  echo "$mode: gst-launch-1.0 $line"
  # shellcheck disable=SC2086
  GST_TRACERS="latency(flags=pipeline+element)" GST_DEBUG="GST_TRACER:7" GST_DEBUG_NO_COLOR=1 \
    gst-launch-1.0 -q $line 2>"$log" >/dev/null
  python3 - "$mode" "$log" <<'PY'
import re, statistics, sys
mode, path = sys.argv[1], sys.argv[2]
t = open(path).read()
def q(v, p):
    v = sorted(v)
    return v[min(len(v) - 1, int(p * len(v)))]
def line(name, v):
    return '  %-26s n=%4d  median %6.2f ms  p95 %6.2f ms  max %6.1f ms' % (
        name, len(v), statistics.median(v) / 1e6, q(v, .95) / 1e6, max(v) / 1e6)
total = [int(x) for x in re.findall(
    r' latency, src-element-id=[^,]*, src-element=\(string\)[^,]*, src=[^,]*, '
    r'sink-element-id=[^,]*, sink-element=\(string\)records, sink=[^,]*, time=\(guint64\)(\d+)', t)]
if not total:
    sys.exit('latency-bench: the tracer logged no latency (is GStreamer built with tracers?)')
print(line('camera to record', total))
per = {}
for name, v in re.findall(
        r'element-latency, element-id=[^,]*, element=\(string\)([A-Za-z_]+?)\d*, src=[^,]*, time=\(guint64\)(\d+)', t):
    per.setdefault(name, []).append(int(v))
for name, v in per.items():
    if name != 'capsfilter':
        print(line(name, v))
PY
done
# What mcvolume declares: the LATENCY query on its src pad in a live rig
# (Debian's python3-gi lives in the system Python).
py=/usr/bin/python3
[ -x "$py" ] || py=python3
"$py" - "$rig" <<'PY' || echo "  (the LATENCY query needs python3-gi and gir1.2-gstreamer-1.0)"
import sys, time
import gi
gi.require_version('Gst', '1.0')
from gi.repository import Gst
Gst.init(None)
desc = f'mcvolume name=m rig={sys.argv[1]} ! fakesink sync=false ' + ' '.join(
    f'mcvscenesrc camera={c} is-live=true num-buffers=30 ! video/x-raw,framerate=30/1 '
    f'! silhouettesegment ! m.sink_{c}' for c in range(5))
p = Gst.parse_launch(desc)
p.set_state(Gst.State.PLAYING)
p.get_state(5 * Gst.SECOND)
time.sleep(0.3)
q = Gst.Query.new_latency()
p.get_by_name('m').get_static_pad('src').query(q)
live, lo, hi = q.parse_latency()
print('  mcvolume answers LATENCY: live %s, min %.1f ms, max %.1f ms' % (live, lo / 1e6, hi / 1e6))
p.set_state(Gst.State.NULL)
PY
