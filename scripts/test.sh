#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Installs what is missing, builds, and runs every test (meson test runs them
# on a private plugin registry pointed at the build tree), then the whole
# suite again under AddressSanitizer and UBSan in ./build-asan
# (scripts/sanitize.sh). Exits non-zero if any test fails in either; the last
# line counts both.
#   scripts/test.sh [--no-sanitizers] [meson test arguments]
# --no-sanitizers (or MCV_SANITIZERS=0) runs the normal suite only.
# MCV_SANITIZERS_REQUIRED=0 runs the sanitizer phase and reports it, but only
# the normal suite decides the exit status (.ci/run, until one whole
# sanitized run of the tree is green: docs/RELIABILITY.md);
# MCV_SANITIZERS_TIMEOUT=SECONDS bounds that phase.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
sanitizers=${MCV_SANITIZERS:-1}
args=()
for a in "$@"; do
  if [ "$a" = --no-sanitizers ]; then sanitizers=0; else args+=("$a"); fi
done
"$here/scripts/deps.sh"
"$here/scripts/build.sh"
cd "$here"
set +e
meson test -C build --print-errorlogs --num-processes 2 "${args[@]}" 2>&1 \
  | tee build/meson-logs/test-run.txt
status=${PIPESTATUS[0]}
set -e
count() { awk -v k="$1" '$1 == k ":" { print $2 }' "$2" | tail -n 1; }
passed() { local n; n=$(count Ok "$1"); echo "${n:-0}"; }
failed() { local f t; f=$(count Fail "$1"); t=$(count Timeout "$1"); echo $(( ${f:-0} + ${t:-0} )); }
ok=$(passed build/meson-logs/test-run.txt); fail=$(failed build/meson-logs/test-run.txt)
echo "normal: $ok passed, $fail failed"
if [ "$sanitizers" != 0 ]; then
  san_log=build-asan/meson-logs/test-run.txt
  rm -f "$san_log"
  set +e
  if [ -n "${MCV_SANITIZERS_TIMEOUT:-}" ]; then
    timeout "$MCV_SANITIZERS_TIMEOUT" bash "$here/scripts/sanitize.sh" "${args[@]}"
  else
    bash "$here/scripts/sanitize.sh" "${args[@]}"
  fi
  san_status=$?
  set -e
  san_ok=0; san_fail=1  # a sanitizer build that did not get to its tests
  if [ -f "$san_log" ]; then san_ok=$(passed "$san_log"); san_fail=$(failed "$san_log"); fi
  [ "$san_status" -eq 0 ] || [ "$san_fail" -gt 0 ] || san_fail=1
  if [ "${MCV_SANITIZERS_REQUIRED:-1}" = 0 ]; then
    echo "sanitizer phase (reported, not deciding): $san_ok tests passed, $san_fail failed, exit $san_status"
  else
    ok=$(( ok + san_ok )); fail=$(( fail + san_fail ))
    [ "$status" -ne 0 ] || status=$san_status
  fi
fi
echo "$ok passed, $fail failed"
exit "$status"
