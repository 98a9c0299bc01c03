#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Runs docs/examples/measure-bus-and-meta on two frame sets and checks its
# report: two measurements from each place, none disagreeing, and volumes of
# the ball's five-view visual hull (208.75 cm^3 ball, hull a few % larger).
set -eu
exe=$1
rig=$2
out=$("$exe" "$rig" 2 20000) || { echo "$out"; echo "example exited non-zero" >&2; exit 1; }
echo "$out"
echo "$out" | grep -q '^2 measurements on the bus, 2 metas, 0 disagreeing$' ||
  { echo "expected 2 agreeing measurements" >&2; exit 1; }
[ "$(echo "$out" | grep -c '^bus ')" -eq 2 ] && [ "$(echo "$out" | grep -c '^meta ')" -eq 2 ] ||
  { echo "expected two bus and two meta lines" >&2; exit 1; }
echo "$out" | awk '/^(bus|meta) / {
    v = $4; n++
    if (v < 208.75 || v > 230) { print "volume out of range: " $0 > "/dev/stderr"; bad = 1 }
  } END { exit bad || n != 4 }'
