#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Builds docs/examples/measure-bus-and-meta.c with the command line of
# docs/EMBEDDING.md, against the build tree's uninstalled pkg-config file
# (what `meson install` puts in the system differs only in its paths), and
# runs it.
set -eu
cc=$1
src=$2
rig=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export PKG_CONFIG_PATH="$MCV_BUILD_ROOT/meson-uninstalled${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
flags=$(pkg-config --cflags --libs gstreamer-1.0 gstmcvolumemeta-1.0)
echo "$cc $src -o measure-bus-and-meta $flags"
# shellcheck disable=SC2086
"$cc" "$src" -o "$tmp/measure-bus-and-meta" $flags
LD_LIBRARY_PATH="$MCV_BUILD_ROOT/plugins/meta${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
  "$tmp/measure-bus-and-meta" "$rig" 1 20000 > "$tmp/out" || { cat "$tmp/out"; exit 1; }
cat "$tmp/out"
grep -q '^1 measurements on the bus, 1 metas, 0 disagreeing$' "$tmp/out"
