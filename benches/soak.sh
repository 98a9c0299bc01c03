#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# Soak: the elements for a long time, each soak in a process of its own
# (benches/soak/soak.py, Python with the GStreamer bindings) that samples its
# own RSS (VmRSS), open file descriptors and threads while it runs, and checks
# every record it gets, the JSON lines and the bus messages alike:
#   sets     SETS frame sets through mcvolume (five mcvscenesrc output=mask,
#            every-set): one record per set, set 0 .. SETS-1 each once and in
#            order, the last set before EOS included;
#   segment  FRAMES frames (five cameras) through silhouettesegment with the
#            empty belt as background= (realistic I420 renders) into mcvolume:
#            every frame segmented, one record per set, every box the same;
#   objects  OBJECTS balls on a belt through mcvolume trigger=per-object:
#            exactly one record per ball that was fully in view, the last
#            one still in view at EOS, and one (complete false) for the ball
#            entering at EOS; each record matched to its ball by its box;
#   cycles   CYCLES cycles NULL -> PLAYING -> NULL of a five-camera line
#            (mcvscenesrc ! silhouettesegment background= ! mcvolume), every
#            other one stopped while measuring;
#   seeks    CYCLES flushing seeks on a replay of pipelines/record.sh
#            --synthetic, every other one played on to EOS.
# After a warm-up (a tenth of the run; for cycles and seeks a fifth, at least
# 10), RSS may grow by less than 2 MB and fds and threads must stay flat,
# judged on their floor: the lowest of the last tenth of the samples against
# the lowest of the first tenth (a sample also counts the frames in flight at
# that instant, 0.9 MB each, and GLib's pool keeps idle threads a while). Every
# state change, seek and stream has a bounded wait: one that hangs is a
# failure naming the cycle or seek. One line PASS or FAIL per soak with its
# figures; exit status non-zero if any failed.
#
#   benches/soak.sh BUILD_DIR [--quick] [--sets N] [--frames N] [--objects N]
#                             [--cycles N] [--points N] [--soaks "sets segment ..."]
#                             [--trace DIR]
#
# Defaults (issue 12): 100000 sets, 10000 frames, 1000 objects, 100 cycles and
# seeks. --quick: a small run of each (a minute or two), to check the script.
# --trace DIR writes each soak's samples (seconds, progress, RSS and anonymous
# RSS in kB, fds, threads) to DIR/SOAK.txt.
#
# glibc's malloc keeps freed blocks of frame size in its heaps (its mmap
# threshold adapts upwards), which makes RSS jump by tens of MB with no leak;
# the soaks run with MALLOC_MMAP_THRESHOLD_=131072, so every freed frame goes
# back to the system and RSS follows what is really held.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
[ $# -gt 0 ] && [ "${1#--}" = "$1" ] || { sed -n '33,35p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
build="$(cd "$1" && pwd)"; shift
sets=100000
frames=10000
objects=1000
cycles=100
points=2000
soaks="sets segment objects cycles seeks"
trace=""
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) sets=2000; frames=1000; objects=5; cycles=12; shift ;;
    --sets) sets="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --objects) objects="$2"; shift 2 ;;
    --cycles) cycles="$2"; shift 2 ;;
    --points) points="$2"; shift 2 ;;
    --soaks) soaks="$2"; shift 2 ;;
    --trace) trace="$(mkdir -p "$2" && cd "$2" && pwd)"; shift 2 ;;
    -h|--help) sed -n '4,45p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "soak.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -f "$build/plugins/libgstmcvolume.so" ] || {
  echo "soak.sh: no plugin in $build/plugins (build first)" >&2; exit 1; }
python=python3
for p in /usr/bin/python3 python3; do
  if "$p" -c 'import gi; gi.require_version("Gst", "1.0"); gi.require_version("GstApp", "1.0")' 2>/dev/null; then
    python="$p"; break
  fi
done
"$python" -c 'import gi' 2>/dev/null || {
  echo "soak.sh: needs Python's GStreamer bindings (apt-get install -y python3-gi python3-gst-1.0)" >&2; exit 1; }
export GST_PLUGIN_PATH_1_0="$build/plugins"
export GST_REGISTRY_1_0="$build/benches/soak-registry.bin"
mkdir -p "$build/benches"
export MALLOC_MMAP_THRESHOLD_=131072
rig="$here/calibration/rig/default-rig.yml"

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(free -g | awk '/^Mem:/ { print $2 " GB" }')"
echo "start $(date -u '+%F %H:%M:%S') UTC, load $(cut -d' ' -f1-3 /proc/loadavg); $(git -C "$here" describe --always --dirty 2>/dev/null || echo unknown)"
failed=0
for soak in $soaks; do
  case $soak in
    sets) args=(--n "$sets") ;;
    segment) args=(--n "$frames") ;;
    objects) args=(--n "$objects") ;;
    cycles) args=(--n "$cycles" --frames 8) ;;
    seeks) args=(--n "$cycles" --frames 20) ;;
    *) echo "soak.sh: unknown soak '$soak'" >&2; exit 2 ;;
  esac
  [ -z "$trace" ] || args+=(--trace "$trace/$soak.txt")
  echo "== $soak: soak.py $soak ${args[*]} --points $points  (load $(cut -d' ' -f1-3 /proc/loadavg))"
  start=$(date +%s)
  rc=0
  "$python" "$here/benches/soak/soak.py" "$soak" "${args[@]}" --rig "$rig" --points "$points" || rc=$?
  echo "   $soak: $(( $(date +%s) - start )) s wall, load now $(cut -d' ' -f1-3 /proc/loadavg)"
  [ "$rc" -eq 0 ] || failed=$((failed + 1))
done
echo "end $(date -u '+%F %H:%M:%S') UTC, load $(cut -d' ' -f1-3 /proc/loadavg)"
if [ "$failed" -gt 0 ]; then
  echo "soak: $failed of $(echo $soaks | wc -w) soaks FAILED"
  exit 1
fi
echo "soak: all $(echo $soaks | wc -w) soaks PASS"
