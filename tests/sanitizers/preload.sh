#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# The `meson test --wrapper` of scripts/sanitize.sh: runs one test with the
# sanitizer runtimes preloaded, so that every process the test starts
# (gst-launch-1.0 from the pipeline scripts, gst-plugin-scanner, python3 with
# PyGObject, the example built with plain cc) can load the ASan/UBSan-built
# plugin and runs under the same checks. The instrumented test programs load
# the same runtimes themselves; preloading them first changes nothing there.
#   preload.sh PROGRAM [ARGS...]   (MCV_SANITIZER_PRELOAD: the runtimes, ':'-separated)
set -eu
: "${MCV_SANITIZER_PRELOAD:?set by scripts/sanitize.sh}"
LD_PRELOAD="$MCV_SANITIZER_PRELOAD${LD_PRELOAD:+:$LD_PRELOAD}"
export LD_PRELOAD
exec "$@"
