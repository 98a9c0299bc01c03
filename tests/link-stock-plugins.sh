#!/bin/sh
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Links GStreamer's own plugins (core elements, videoconvert, codecs, ...)
# into a folder of the build tree, leaving out any installed copy of ours,
# so tests run on a private registry that can only find the build tree's
# mcvolume plugin: GST_PLUGIN_SYSTEM_PATH_1_0 stays empty.
#   link-stock-plugins.sh SYSTEM_PLUGIN_DIR OUTPUT_DIR
set -e
src="$1"
out="$2"
rm -rf "$out"
mkdir -p "$out"
for f in "$src"/libgst*.so; do
  [ -e "$f" ] || continue
  case "$(basename "$f")" in
    libgstmcvolume*) continue ;;
  esac
  ln -s "$f" "$out/$(basename "$f")"
done
