#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# Builds gst-mcvolume with AddressSanitizer and UndefinedBehaviorSanitizer in
# ./build-asan and runs the whole meson suite there. Any memory error, any
# undefined behaviour (UBSan does not recover: -fno-sanitize-recover=all) and
# any leak of ours fails the test it happens in. Ends with one line
# "sanitizers: N passed, N failed". Arguments go to `meson test` (a test name,
# --suite NAME, ...). scripts/test.sh runs it after the normal suite.
#
#   scripts/sanitize.sh [meson test arguments]
#   scripts/sanitize.sh --thread [meson test arguments]
#
# --thread builds ./build-tsan with ThreadSanitizer instead and runs the
# element and pipeline tests (suites elements, e2e, production and the
# silhouettesegment element test), or the tests named. Its reports go to
# build-tsan/tsan/ (one file per process) as well as to the test logs.
#
# The programs the tests start are not built with the sanitizers
# (gst-launch-1.0 from the pipeline scripts, gst-plugin-scanner, python3 with
# PyGObject, the embedding example built with plain cc), yet they load the
# instrumented plugin: tests/sanitizers/preload.sh, the wrapper of every test,
# preloads the sanitizer runtimes for the test and all it starts, so those
# processes run under the same checks. No test is left out.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
cd "$here"
supp="$here/tests/sanitizers"

mode=address
if [ "${1:-}" = --thread ]; then mode=thread; shift; fi

# The runtimes the build linked, for the programs that were not built with
# them (libasan first, as ASan requires).
runtime() { readlink -f "$(gcc -print-file-name="$1")"; }

if [ "$mode" = address ]; then
  dir=build-asan
  flags='-fno-sanitize-recover=all -fno-omit-frame-pointer'
  sanitize=address,undefined
  MCV_SANITIZER_PRELOAD="$(runtime libasan.so):$(runtime libubsan.so)"
  # halt_on_error: the first error ends the process with a report.
  # fast_unwind_on_malloc=0: Debian's GLib, GStreamer and OpenCV have no frame
  #   pointers, so only the slow unwinder records whole allocation stacks, and
  #   the suppressions match on those frames.
  export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:fast_unwind_on_malloc=0:malloc_context_size=30:check_initialization_order=1:strict_init_order=1
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:report_error_type=1
  export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
  # -t: the sanitizers make the numeric tests several times slower than the
  # timeouts of the normal build allow for.
  multiplier=4
  label=sanitizers
else
  dir=build-tsan
  flags='-fno-omit-frame-pointer'
  sanitize=thread
  MCV_SANITIZER_PRELOAD="$(runtime libtsan.so)"
  mkdir -p "$dir/tsan"
  rm -f "$dir"/tsan/report.*
  # Every report is kept (halt_on_error=0) and fails its test (exitcode 66).
  export TSAN_OPTIONS="halt_on_error=0:second_deadlock_stack=1:history_size=4:log_path=$here/$dir/tsan/report:suppressions=$supp/tsan.supp:print_suppressions=0"
  multiplier=8
  label=tsan
  if [ $# -eq 0 ]; then
    set -- --suite elements --suite e2e --suite production silhouettesegment-element
  fi
fi
export MCV_SANITIZER_PRELOAD

if [ ! -f "$dir/build.ninja" ]; then
  CC=gcc CXX=g++ meson setup "$dir" \
    -Db_sanitize="$sanitize" -Db_lundef=false \
    -Dbenchmarks=disabled \
    -Dc_args="$flags" -Dcpp_args="$flags"
fi
start=$(date +%s)
meson compile -C "$dir" -j "$(nproc)"
echo "sanitize: build took $(( $(date +%s) - start )) s"

# GLib's slice allocator would hide GstBuffer/GstMiniObject use-after-free
# from ASan: every g_slice goes through malloc instead.
export G_SLICE=always-malloc G_DEBUG=gc-friendly

log="$dir/meson-logs/test-run.txt"
rm -f "$log"
mkdir -p "$dir/meson-logs"
start=$(date +%s)
set +e
meson test -C "$dir" --print-errorlogs --num-processes "$(nproc)" -t "$multiplier" \
  --wrapper "$supp/preload.sh" "$@" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e
echo "sanitize: tests took $(( $(date +%s) - start )) s"
if [ "$mode" = thread ]; then
  echo "sanitize: $(cat "$dir"/tsan/report.* 2>/dev/null | grep -c '^WARNING: ThreadSanitizer') ThreadSanitizer reports in $dir/tsan/"
fi
count() { awk -v k="$1" '$1 == k ":" { print $2 }' "$log" | tail -n 1; }
ok=$(count Ok); fail=$(count Fail); timeouts=$(count Timeout); skipped=$(count Skipped)
[ "${skipped:-0}" -gt 0 ] || skipped=
echo "$label: ${ok:-0} passed, $(( ${fail:-0} + ${timeouts:-0} )) failed${skipped:+, $skipped skipped}"
exit "$status"
