#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (meson test runs them
# on a private plugin registry pointed at the build tree). Exits non-zero if
# any test fails.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/scripts/deps.sh"
"$here/scripts/build.sh"
cd "$here"
meson test -C build --print-errorlogs --num-processes 2 "$@"
