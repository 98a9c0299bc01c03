#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Builds docs/examples/measure-bus-and-meta.c with the command line of
# docs/EMBEDDING.md and runs it.
#
#   check-c-pkg-config.sh CC EXAMPLE.c RIG [PC_DIR LIB_DIR [DESTDIR]]
#
# By default against the build tree's uninstalled pkg-config file (what
# `meson install` puts in the system differs only in its paths) and meta
# library. With PC_DIR and LIB_DIR, against an installed
# gstmcvolumemeta-1.0.pc and library (tests/e2e/install_prefix_test.sh);
# DESTDIR when that install is staged: the paths the flags give below the
# .pc file's prefix are then taken below DESTDIR, as the staged files are.
set -eu
cc=$1
src=$2
rig=$3
pc_dir=${4:-$MCV_BUILD_ROOT/meson-uninstalled}
lib_dir=${5:-$MCV_BUILD_ROOT/plugins/meta}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export PKG_CONFIG_PATH="$pc_dir${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
flags=$(pkg-config --cflags --libs gstreamer-1.0 gstmcvolumemeta-1.0)
if [ $# -ge 6 ]; then
  prefix=$(pkg-config --variable=prefix gstmcvolumemeta-1.0)
  flags=$(echo "$flags" | sed -e "s|-I$prefix/|-I$6$prefix/|g" -e "s|-L$prefix/|-L$6$prefix/|g")
fi
echo "$cc $src -o measure-bus-and-meta $flags"
# shellcheck disable=SC2086
"$cc" "$src" -o "$tmp/measure-bus-and-meta" $flags
LD_LIBRARY_PATH="$lib_dir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
  "$tmp/measure-bus-and-meta" "$rig" 1 20000 > "$tmp/out" || { cat "$tmp/out"; exit 1; }
cat "$tmp/out"
grep -q '^1 measurements on the bus, 1 metas, 0 disagreeing$' "$tmp/out"
