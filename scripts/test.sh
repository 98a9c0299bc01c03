#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (meson test runs them
# on a private plugin registry pointed at the build tree). Exits non-zero if
# any test fails.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/scripts/deps.sh"
"$here/scripts/build.sh"
cd "$here"
set +e
meson test -C build --print-errorlogs --num-processes 2 "$@" 2>&1 \
  | tee build/meson-logs/test-run.txt
status=${PIPESTATUS[0]}
set -e
count() { awk -v k="$1" '$1 == k ":" { print $2 }' build/meson-logs/test-run.txt | tail -n 1; }
ok=$(count Ok); fail=$(count Fail); timeouts=$(count Timeout)
echo "${ok:-0} passed, $(( ${fail:-0} + ${timeouts:-0} )) failed"
exit "$status"
