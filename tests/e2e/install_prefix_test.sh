#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# The project as a packager installs it: configured with
# --prefix=/opt/gst-mcvolume, `meson install` into a staging folder
# (DESTDIR), then used from there:
# - every file lands below the prefix: the plugin in
#   <prefix>/<libdir>/gstreamer-1.0, the meta header as
#   <prefix>/include/gstreamer-1.0/gst/mcvolume/gstmcvolumemeta.h;
# - the plugin exports GStreamer's plugin descriptor only, the meta library
#   its public API (gst_* functions) only;
# - gst-inspect-1.0 finds the staged plugin through GST_PLUGIN_PATH alone
#   (no system plugin folder, a private registry, no LD_LIBRARY_PATH) and
#   shows project()'s version;
# - the staged pipelines/synthetic.sh measures the README's demo with the
#   staged plugin and the rig installed beside it, 215.92 +- 0.258 cm^3;
# - gstmcvolumemeta-1.0.pc names the prefix and gives
#   <prefix>/include/gstreamer-1.0, and docs/examples/measure-bus-and-meta.c
#   builds with it (its paths taken below the staging folder) and reads
#   the same measurements from the bus and the meta
#   (tests/examples/check-c-pkg-config.sh).
#
#   install_prefix_test.sh CC EXAMPLE.c RIG
#
# The /opt build is configured once, without tests and benchmarks, in
# tests/e2e/install-prefix/build of the build tree, and kept: the first run
# compiles the library, plugin and tools once more (9 minutes measured on
# two busy cores), later runs rebuild only what changed (a minute with the
# install and the demo). Needs MCV_SOURCE_ROOT, MCV_BUILD_ROOT and the plugin environment
# of tests/meson.build (its folder of stock GStreamer plugins).
set -euo pipefail

cc=$1
example=$2
rig=$3
prefix=/opt/gst-mcvolume
work="$MCV_BUILD_ROOT/tests/e2e/install-prefix"
build="$work/build"
stage="$work/stage"
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

option() {  # option BUILD_DIR NAME: a build's value of a meson option
  meson introspect --buildoptions "$1" |
    python3 -c 'import json, sys; print(next(o["value"] for o in json.load(sys.stdin) if o["name"] == sys.argv[1]))' "$2"
}
# The layout does not depend on sanitizers: a sanitized build tree
# (scripts/sanitize.sh) leaves this test to the normal one rather than
# build the project once more.
if [ "$(option "$MCV_BUILD_ROOT" b_sanitize)" != none ]; then
  echo "skipped: $MCV_BUILD_ROOT is a sanitizer build; the normal build runs this test"
  exit 77
fi

# --- Configure, build, stage ---------------------------------------------
mkdir -p "$work"
if [ ! -f "$build/meson-private/coredata.dat" ]; then
  rm -rf "$build"
  meson setup "$build" "$MCV_SOURCE_ROOT" --prefix="$prefix" \
    -Dtests=disabled -Dbenchmarks=disabled >"$work/setup.log" 2>&1 ||
    { cat "$work/setup.log" >&2; echo "meson setup --prefix=$prefix failed" >&2; exit 1; }
fi
[ "$(option "$build" prefix)" = "$prefix" ] || { echo "$build is not configured for $prefix" >&2; exit 1; }
rm -rf "$stage"
meson install -C "$build" --destdir "$stage" >"$work/install.log" 2>&1 ||
  { tail -n 40 "$work/install.log" >&2; echo "meson install --destdir $stage failed" >&2; exit 1; }
libdir="$(option "$build" libdir)"
root="$stage$prefix"

# Nothing outside the prefix.
outside="$(find "$stage" -mindepth 1 \( -type f -o -type l \) | sed "s|^$stage||" | grep -v "^$prefix/" || true)"
[ -z "$outside" ] || fail "installed outside $prefix: $outside"

plugin="$root/$libdir/gstreamer-1.0/libgstmcvolume.so"
meta_lib="$root/$libdir/libgstmcvolumemeta-1.0.so"
header="$root/include/gstreamer-1.0/gst/mcvolume/gstmcvolumemeta.h"
for f in "$plugin" "$meta_lib" "$header" "$root/$libdir/pkgconfig/gstmcvolumemeta-1.0.pc" \
  "$root/share/gst-mcvolume/pipelines/synthetic.sh" "$root/share/gst-mcvolume/rig/default-rig.yml" \
  "$root/bin/mcv-calibrate"; do
  [ -e "$f" ] || fail "not installed: ${f#"$stage"}"
done
[ "$failures" -eq 0 ] || { find "$stage" -type f >&2; exit 1; }

# --- What the libraries export ---------------------------------------------
exports() { nm -D --defined-only "$1" | awk '$2 ~ /^[TDBRVWui]$/ { print $3 }' | sort; }
[ "$(exports "$plugin" | tr '\n' ' ')" = "gst_plugin_mcvolume_get_desc gst_plugin_mcvolume_register " ] ||
  fail "the plugin exports more than its descriptor: $(exports "$plugin" | head -n 20 | tr '\n' ' ')"
! exports "$meta_lib" | grep -qv '^gst_' ||
  fail "the meta library exports other than gst_*: $(exports "$meta_lib" | grep -v '^gst_' | head -n 20 | tr '\n' ' ')"
for f in gst_mcvolume_meta_api_get_type gst_mcvolume_meta_get_info gst_buffer_add_mcvolume_meta \
  gst_buffer_get_mcvolume_meta; do
  exports "$meta_lib" | grep -qx "$f" || fail "the meta library does not export $f"
  grep -q "\<$f\>" "$header" || fail "the installed header does not declare $f"
done

# --- The staged plugin, found by GST_PLUGIN_PATH alone ------------------------
export GST_PLUGIN_SYSTEM_PATH_1_0=''
export GST_PLUGIN_PATH_1_0="$root/$libdir/gstreamer-1.0:$MCV_BUILD_ROOT/tests/stock-plugins"
export GST_REGISTRY_1_0="$work/registry.bin"
rm -f "$GST_REGISTRY_1_0"
unset LD_LIBRARY_PATH
version="$(meson introspect --projectinfo "$build" | python3 -c 'import json, sys; print(json.load(sys.stdin)["version"])')"
inspect="$(gst-inspect-1.0 mcvolume 2>&1)" || fail "gst-inspect-1.0 mcvolume: $inspect"
grep -qE "^  Filename +$plugin\$" <<< "$inspect" || fail "gst-inspect-1.0 does not load $plugin: $inspect"
grep -qE "^  Version +$version\$" <<< "$inspect" || fail "gst-inspect-1.0 shows no version $version: $inspect"

status=0
out="$(cd "$work" && "$root/share/gst-mcvolume/pipelines/synthetic.sh" 2>"$work/err")" || status=$?
[ "$status" -eq 0 ] || fail "the staged synthetic.sh exits $status: $(cat "$work/err")"
grep -qF "rig=$root/share/gst-mcvolume/rig/default-rig.yml " "$work/err" ||
  fail "the staged synthetic.sh does not use the rig installed beside it: $(cat "$work/err")"
grep -qF '"volume":215.91547837264835,' <<< "$out" || fail "the staged synthetic.sh: not the demo record: $out"
grep -qF 'measured volume: 215.92 cm^3 +- 0.258 cm^3 (standard error)' <<< "$out" ||
  fail "the staged synthetic.sh: not the demo's summary line: $out"

# --- The header and the .pc file ----------------------------------------------
pc_dir="$root/$libdir/pkgconfig"
[ "$(PKG_CONFIG_PATH="$pc_dir" pkg-config --variable=prefix gstmcvolumemeta-1.0)" = "$prefix" ] ||
  fail "gstmcvolumemeta-1.0.pc does not name the prefix $prefix"
cflags="$(PKG_CONFIG_PATH="$pc_dir" pkg-config --cflags-only-I gstmcvolumemeta-1.0)"
[[ " $cflags " == *" -I$prefix/include/gstreamer-1.0 "* ]] ||
  fail "gstmcvolumemeta-1.0.pc gives '$cflags', not -I$prefix/include/gstreamer-1.0"
bash "$MCV_SOURCE_ROOT/tests/examples/check-c-pkg-config.sh" "$cc" "$example" "$rig" \
  "$pc_dir" "$root/$libdir" "$stage" || fail "the example built against the staged .pc file"

if [ "$failures" -gt 0 ]; then
  echo "$failures failure(s)" >&2
  exit 1
fi
echo "--prefix=$prefix staged in $stage: plugin, header, .pc and synthetic.sh work from there"
