#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Every command-line tool on GOption (tools/tool.h): --version prints
# "NAME VERSION" with the project's version, --help lists every option and
# exits 0, `--opt=value` reaches the option as `--opt value` does, and an
# unknown option or a bad value is named, exit status 2.
#   tools_cli_test.sh VERSION TOOL...
set -uo pipefail
version=$1
shift
fail=0
bad() {
  echo "FAIL: $*" >&2
  fail=1
}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# expect_error TOOL STATUS TEXT ARG...: TOOL ARG... exits STATUS and its
# stderr holds TEXT.
expect_error() {
  local tool=$1 status=$2 text=$3
  shift 3
  "$tool" "$@" >"$work/out" 2>"$work/err"
  local rc=$?
  [ "$rc" -eq "$status" ] || bad "$(basename "$tool") $*: exit $rc, expected $status: $(cat "$work/err")"
  grep -qF -- "$text" "$work/err" || bad "$(basename "$tool") $*: no '$text' in: $(cat "$work/err")"
}

# A bad value in each of the forms, per tool: the option, and the value.
declare -A option=(
  [mcv-fit-adjustment]=method [mcv-accuracy]=runs [mcv-dev-report]=points
  [mcv-passage-eval]=masks [mcv-calibrate]=outlier-ratio
)
for tool in "$@"; do
  name=$(basename "$tool")
  out=$("$tool" --version 2>&1)
  [ "$out" = "$name $version" ] || bad "$name --version printed '$out', expected '$name $version'"
  "$tool" --help >"$work/help" 2>&1 || bad "$name --help: exit $?"
  grep -q "^usage: $name " "$work/help" || bad "$name --help: no usage line"
  grep -q -- "--version" "$work/help" || bad "$name --help: no --version"
  grep -q "Exit status" "$work/help" || bad "$name --help: says nothing of its exit status"
  opt=${option[$name]:-}
  [ -n "$opt" ] || {
    bad "$name: no option to try"
    continue
  }
  grep -q -- "--$opt=" "$work/help" || bad "$name --help: no --$opt"
  expect_error "$tool" 2 "--$opt 'bogus'" "--$opt=bogus"
  expect_error "$tool" 2 "--$opt 'bogus'" "--$opt" bogus
  expect_error "$tool" 2 "--frobnicate" --frobnicate=1
  expect_error "$tool" 2 "--$opt" "--$opt"
done

# And a whole run with every option spelled --opt=value.
for tool in "$@"; do
  [ "$(basename "$tool")" = mcv-fit-adjustment ] || continue
  printf 'id,true_volume_cm3\n1,100\n2,200\n3,150\n' >"$work/refs.csv"
  printf '{"volume":105,"object-id":1}\n{"volume":211,"object-id":2}\n{"volume":157.5,"object-id":3}\n' \
    >"$work/m.jsonl"
  a=$("$tool" --reference="$work/refs.csv" --method=ls --value "$work/m.jsonl") ||
    bad "mcv-fit-adjustment --reference=...: exit $?"
  b=$("$tool" --reference "$work/refs.csv" --method ls --value "$work/m.jsonl")
  [ -n "$a" ] && [ "$a" = "$b" ] || bad "mcv-fit-adjustment: '$a' with --opt=value, '$b' without"
done
dev=${MCV_DEV_DATA:-}
for tool in "$@"; do
  [ "$(basename "$tool")" = mcv-dev-report ] || continue
  if [ -f "$dev/ground_truth.json" ]; then
    spec=$("$tool" --dev="$dev" --board-spec) || bad "mcv-dev-report --dev=...: exit $?"
    [ "$spec" = "9x6 20" ] || bad "mcv-dev-report --dev=... --board-spec printed '$spec'"
  fi
done
[ "$fail" -eq 0 ] && echo "tools_cli_test: $# tools answer --version $version and take --opt=value"
exit "$fail"
