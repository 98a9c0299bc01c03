#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Checks that the C++ sources outside plugins/ are laid out as .clang-format
# says (plugins/ keeps GStreamer's element style: plugins/.clang-format).
# Lists the files that differ and exits non-zero; with --fix rewrites them.
#   scripts/check-format.sh [--fix]
set -euo pipefail
cd "$(dirname "$0")/.."
cf=$(command -v clang-format-14 || true)
if [ -z "$cf" ]; then
  echo "check-format: clang-format-14 is not installed (scripts/deps.sh installs it)" >&2
  exit 1
fi
mapfile -t files < <(find lib tests tools calibration benches -type f \
  \( -name '*.cc' -o -name '*.h' -o -name '*.c' \) | sort)
if [ "${1:-}" = --fix ]; then
  "$cf" -i --style=file "${files[@]}"
  echo "check-format: formatted ${#files[@]} files"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  "$cf" --style=file --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "check-format: ${#bad[@]} of ${#files[@]} files differ from .clang-format:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "see the changes with: clang-format-14 --style=file FILE | diff FILE -" >&2
  echo "fix them with: scripts/check-format.sh --fix" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files as .clang-format says"
