#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Runs docs/examples/measure-bus.py on two frame sets and checks it printed
# two measurements of the ball's visual hull with their standard errors, and
# read the same two records (ids and volumes) from the buffers' custom meta.
set -eu
python=$1
script=$2
rig=$3
out=$("$python" "$script" --rig "$rig" --frames 2 --points 20000) ||
  { echo "$out"; echo "example exited non-zero" >&2; exit 1; }
echo "$out"
echo "$out" | grep -q '^2 measurements$' || { echo "expected 2 measurements" >&2; exit 1; }
echo "$out" | grep -q '^2 records in the meta, the same ids and volumes as on the bus$' ||
  { echo "expected the meta to hold the bus's 2 records" >&2; exit 1; }
test "$(echo "$out" | grep -c '^meta: record lane0/[0-9T:.-]*Z/[01]/0  volume 2[0-9][0-9]\.[0-9][0-9] cm^3  calibration [0-9a-f]\{12\}$')" = 2 ||
  { echo "expected two meta lines with id, volume and calibration" >&2; exit 1; }
echo "$out" | awk '/^volume / {
    v = $2; se = $5; n++
    if (v < 208.75 || v > 230 || se <= 0 || se > 0.02 * v) { print "bad: " $0 > "/dev/stderr"; bad = 1 }
  } END { exit bad || n != 2 }'
