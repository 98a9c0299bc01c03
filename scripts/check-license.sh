#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# Checks that every source file and script of the project starts with its
# licence (an SPDX-License-Identifier line) and a copyright line, and that
# LICENSE holds the licence's text. Lists the files without them and exits
# non-zero; with --fix adds the two lines at the top of each (after a #!
# line and a shellcheck directive).
#   scripts/check-license.sh [--fix]
set -euo pipefail
cd "$(dirname "$0")/.."
spdx='SPDX-License-Identifier: LGPL-2.1-or-later'
copyright='Copyright (C) 2026 gst-mcvolume developers'

mapfile -t files < <(
  {
    find lib plugins tests tools calibration benches pipelines scripts docs/examples \
      -type f \( -name '*.cc' -o -name '*.h' -o -name '*.c' -o -name '*.sh' \
      -o -name '*.py' -o -name 'meson.build' -o -name '*.supp' \) 2>/dev/null
    printf '%s\n' meson.build meson_options.txt .ci/run
  } | sort -u)

comment_style() {  # how the file writes a comment: c, cpp or hash
  case "$1" in
    plugins/*.c | plugins/*.h | plugins/*/*.c | plugins/*/*.h | *.c) echo c ;;
    *.cc | *.h) echo cpp ;;
    *) echo hash ;;
  esac
}

has_header() {
  head -n 6 "$1" | grep -qF "$spdx" && head -n 6 "$1" | grep -qF "$copyright"
}

add_header() {
  local f=$1 tmp skip=0
  tmp=$(mktemp)
  case "$(comment_style "$f")" in
    c) printf '/* %s\n * %s */\n' "$spdx" "$copyright" >"$tmp.h" ;;
    cpp) printf '// %s\n// %s\n' "$spdx" "$copyright" >"$tmp.h" ;;
    hash) printf '# %s\n# %s\n' "$spdx" "$copyright" >"$tmp.h" ;;
  esac
  # Keep a #! line and a shellcheck directive where they are, first.
  if head -n 1 "$f" | grep -q '^#!'; then skip=1; fi
  if sed -n "$((skip + 1))p" "$f" | grep -q '^# shellcheck shell='; then skip=$((skip + 1)); fi
  {
    head -n "$skip" "$f"
    cat "$tmp.h"
    tail -n +"$((skip + 1))" "$f"
  } >"$tmp"
  cat "$tmp" >"$f"  # keeps the file's mode
  rm -f "$tmp" "$tmp.h"
}

bad=()
for f in "${files[@]}"; do
  [ -f "$f" ] || continue
  has_header "$f" || bad+=("$f")
done
if [ "${1:-}" = --fix ]; then
  for f in "${bad[@]}"; do add_header "$f"; done
  echo "check-license: added the licence header to ${#bad[@]} files"
  exit 0
fi
status=0
if ! grep -q 'GNU LESSER GENERAL PUBLIC LICENSE' LICENSE 2>/dev/null ||
  ! grep -q 'Version 2.1, February 1999' LICENSE; then
  echo "check-license: LICENSE does not hold the text of the LGPL 2.1" >&2
  status=1
fi
if [ ${#bad[@]} -gt 0 ]; then
  echo "check-license: ${#bad[@]} of ${#files[@]} files lack the lines" >&2
  echo "  // $spdx" >&2
  echo "  // $copyright" >&2
  echo "in their first six lines:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "add them with: scripts/check-license.sh --fix" >&2
  status=1
fi
[ $status -eq 0 ] && echo "check-license: ${#files[@]} files carry the licence; LICENSE is the LGPL 2.1"
exit $status
