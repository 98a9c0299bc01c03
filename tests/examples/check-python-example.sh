#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Runs docs/examples/measure-bus.py on two frame sets and checks it printed
# two measurements of the ball's visual hull with their standard errors.
set -eu
python=$1
script=$2
rig=$3
out=$("$python" "$script" --rig "$rig" --frames 2 --points 20000) ||
  { echo "$out"; echo "example exited non-zero" >&2; exit 1; }
echo "$out"
echo "$out" | grep -q '^2 measurements$' || { echo "expected 2 measurements" >&2; exit 1; }
echo "$out" | awk '/^volume / {
    v = $2; se = $5; n++
    if (v < 208.75 || v > 230 || se <= 0 || se > 0.02 * v) { print "bad: " $0 > "/dev/stderr"; bad = 1 }
  } END { exit bad || n != 2 }'
