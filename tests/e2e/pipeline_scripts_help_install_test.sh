#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# The pipeline scripts as shipped:
# - every script in pipelines/ sources common.sh, and its --help prints its
#   header comment and nothing else: exit 0, no line that is code, every
#   option the script declares named, every option named accepted; without
#   its operands a script shows the command lines of its header;
# - `meson install` into a staging folder (DESTDIR), the prefix then moved
#   to a folder of another name and depth: the staged scripts are the
#   source tree's, their --help is the same, and synthetic.sh run there (and
#   through a symbolic link elsewhere) finds the rig installed beside it and
#   measures the README's demo record, 215.92 +- 0.258 cm^3 (volume
#   215.91547837264835); without that rig it stops, naming what is missing.
#
# Needs MCV_SOURCE_ROOT, MCV_BUILD_ROOT and the plugin environment of
# tests/meson.build.
set -euo pipefail

src="$MCV_SOURCE_ROOT/pipelines"
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

scripts=()
for s in "$src"/*.sh; do
  [ "${s##*/}" = common.sh ] || scripts+=("$s")
done
[ "${#scripts[@]}" -ge 7 ] || fail "only ${#scripts[@]} scripts in $src"

# The header comment of a script, as --help should print it: the comment
# lines after the shebang up to the first other line, without the licence
# lines and the empty comment line after them.
header() {
  sed -n '2,$p' "$1" | sed -n '/^#/!q; p' |
    grep -v -e '^# SPDX-License-Identifier:' -e '^# Copyright' | sed '1{/^#$/d}' |
    sed -e 's/^# \{0,1\}//'
}

# What --help must never print: shell code or raw comment lines.
code_like='^[[:space:]]*#|^[[:space:]]*set -[euxo]|^[[:space:]]*(if|elif|while|for|case) .*(; *then|; *do| in)$'
code_like+='|^[[:space:]]*(then|else|fi|do|done|esac)[[:space:]]*$|;;|\$\(|\$\{|^[[:space:]]*[A-Za-z_][A-Za-z0-9_]*=[^ ]'
code_like+='|^[[:space:]]*(source|\.) "|^[[:space:]]*[A-Za-z_][A-Za-z0-9_]*\(\) *\{|^[[:space:]]*(exit|return)( [0-9]+)?[[:space:]]*$'
code_like+='|(&&|\|\|)[[:space:]]*$|^[[:space:]]*mcv_'

check_help() {  # check_help SCRIPT [SOURCE_SCRIPT]
  local script="$1" name="${1##*/}" out err status=0
  out="$(bash "$script" --help 2>/tmp/mcv-help-err.$$)" || status=$?
  err="$(cat /tmp/mcv-help-err.$$)"
  rm -f /tmp/mcv-help-err.$$
  [ "$status" -eq 0 ] || fail "$name --help exits $status"
  [ -z "$err" ] || fail "$name --help writes on stderr: $err"
  [ -n "$out" ] || fail "$name --help prints nothing"
  [ "$out" = "$(header "${2:-$script}")" ] || fail "$name --help is not its header comment:
$out"
  local bad
  bad="$(printf '%s\n' "$out" | grep -E "$code_like" || true)"
  [ -z "$bad" ] || fail "$name --help prints code:
$bad"
  printf '%s\n' "$out" | grep -q "pipelines/$name" || fail "$name --help shows no command line"
}

# The options a script declares: mcv_option --x, mcv_flag --x,
# mcv_shared_options --x --y.
declared_options() {
  grep -E '^[[:space:]]*mcv_(option|flag|shared_options) ' "$1" |
    grep -oE '(^|[[:space:]])--[a-z][a-z-]*' | tr -d ' \t' | sort -u
}

# Whether the script takes OPTION: "OPTION --help --help" prints the usage
# and exits 0, whether OPTION is a flag or takes the first --help as its
# value; an unknown option exits 2. Nothing runs either way.
accepts() {
  bash "$1" "$2" --help --help >/dev/null 2>&1
}

for s in "${scripts[@]}"; do
  name="${s##*/}"
  grep -qE '^source "\$\(dirname -- "\$\(readlink -f -- "\$\{BASH_SOURCE\[0\]\}"\)"\)/common.sh"$' "$s" ||
    fail "$name does not source common.sh from its own folder"
  check_help "$s"
  help="$(bash "$s" --help)"
  for o in $(declared_options "$s"); do
    printf '%s\n' "$help" | grep -qE -- "(^|[^a-z-])$o([^a-z-]|$)" || fail "$name: --help does not name $o"
  done
  for o in $(printf '%s\n' "$help" | grep -oE -- '(^|[[ ])--[a-z][a-z-]*' | tr -d ' [' | sort -u); do
    [ "$o" = --help ] && continue
    accepts "$s" "$o" || fail "$name: --help names $o, which it does not take"
  done
  if bash "$s" --no-such-option >/dev/null 2>&1; then fail "$name takes --no-such-option"; fi
  # Without its operands a script that takes some shows its command lines.
  if grep -qE 'mcv_parse_options --operands|mcv_usage_error' "$s"; then
    status=0
    err="$(bash "$s" 2>&1 >/dev/null)" || status=$?
    [ "$status" -eq 2 ] || fail "$name without operands exits $status, not 2"
    while IFS= read -r line; do
      grep -qxF -- "$line" <<< "$err" || fail "$name without operands does not show '$line': $err"
    done < <(printf '%s\n' "$help" | grep "^  pipelines/$name ")
  fi
done

# --- A staged install, moved ------------------------------------------------

tmp="$(mktemp -d "${TMPDIR:-/tmp}/mcv-staged-XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
meson install -C "$MCV_BUILD_ROOT" --no-rebuild --quiet --destdir "$tmp/stage" >/dev/null
# Where meson puts the prefix, the scripts and the sample rig.
prefix="$(meson introspect --buildoptions "$MCV_BUILD_ROOT" |
  python3 -c 'import json, sys; print(next(o["value"] for o in json.load(sys.stdin) if o["name"] == "prefix"))')"
installed_path() {  # installed_path SOURCE_FILE: where meson installs it, below the prefix
  meson introspect --installed "$MCV_BUILD_ROOT" |
    python3 -c 'import json, os, sys; print(os.path.relpath(json.load(sys.stdin)[sys.argv[1]], sys.argv[2]))' "$1" "$prefix"
}
installed_scripts="$(installed_path "$src/synthetic.sh")"
installed_scripts="${installed_scripts%/*}"
installed_rig="$(installed_path "$MCV_SOURCE_ROOT/calibration/rig/default-rig.yml")"
[ -d "$tmp/stage$prefix" ] || fail "nothing staged under $tmp/stage$prefix"
# A path with spaces on the way: the scripts keep each path one value.
moved="$tmp/else where/opt/gst-mcvolume relocated"
mkdir -p "${moved%/*}"
mv "$tmp/stage$prefix" "$moved"
installed="$moved/$installed_scripts"
rig="$moved/$installed_rig"

for s in "$src"/*.sh; do
  name="${s##*/}"
  if [ ! -f "$installed/$name" ]; then fail "$name is not installed"; continue; fi
  cmp -s "$s" "$installed/$name" || fail "the installed $name differs from pipelines/$name"
  if [ "$name" != common.sh ]; then
    [ -x "$installed/$name" ] || fail "the installed $name is not executable"
    check_help "$installed/$name" "$s"
  fi
done

# The README's demo, from the moved copy and through a link to it.
mkdir -p "$tmp/bin"
ln -s "$installed/synthetic.sh" "$tmp/bin/mcv-demo"
for run in "$installed/synthetic.sh" "$tmp/bin/mcv-demo"; do
  status=0
  out="$(cd "$tmp" && "$run" 2>"$tmp/err")" || status=$?
  err="$(cat "$tmp/err")"
  [ "$status" -eq 0 ] || fail "$run exits $status: $err"
  grep -qF "rig=${rig// /\\ } " <<< "$err" || fail "$run does not use the rig installed beside it ($rig): $err"
  grep -qF '"volume":215.91547837264835,' <<< "$out" || fail "$run: not the demo record: $out"
  grep -qF 'measured volume: 215.92 cm^3 +- 0.258 cm^3 (standard error)   true volume: 208.75 cm^3 (sphere, r = 36.8 mm)' \
    <<< "$out" || fail "$run: not the demo's summary line: $out"
done

# Images whose paths have spaces, measured by the moved copy.
masks=()
for n in 0 1 2 3 4; do
  gst-launch-1.0 -q mcvscenesrc camera=$n output=mask num-buffers=1 ! pngenc ! \
    filesink location="$tmp/else where/mask $n.png" || fail "cannot render mask $n"
  masks+=("$tmp/else where/mask $n.png")
done
status=0
out="$("$installed/measure-images.sh" --masks "$rig" "${masks[@]}" 2>"$tmp/err")" || status=$?
[ "$status" -eq 0 ] || fail "measure-images.sh on paths with spaces exits $status: $(cat "$tmp/err")"
grep -q '"complete":true' <<< "$out" || fail "measure-images.sh on paths with spaces: no complete record: $out"

# Without its rig the moved copy stops: it never takes a rig from elsewhere.
mv "${rig%/*}" "$tmp/rig-away"
status=0
"$installed/synthetic.sh" >/dev/null 2>"$tmp/err" || status=$?
[ "$status" -eq 1 ] || fail "synthetic.sh without its rig exits $status, not 1"
grep -q "no sample rig beside $installed" "$tmp/err" || fail "synthetic.sh without its rig says: $(cat "$tmp/err")"
status=0
"$installed/record.sh" --synthetic "$tmp/x.mkv" >/dev/null 2>"$tmp/err" || status=$?
[ "$status" -eq 1 ] || fail "record.sh without its rig exits $status, not 1"
grep -q "no sample rig beside $installed" "$tmp/err" || fail "record.sh without its rig says: $(cat "$tmp/err")"

if [ "$failures" -gt 0 ]; then
  echo "$failures failure(s)" >&2
  exit 1
fi
echo "${#scripts[@]} scripts: help is the header; staged install moved to $moved measures the demo"
