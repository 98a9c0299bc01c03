#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# The main job from a fresh clone: install what is missing, build, and run
# the synthetic five-camera demo (the paper's ball through silhouettesegment
# and mcvolume), printing the measured volume beside the true one.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/scripts/deps.sh"
"$here/scripts/build.sh"
export GST_PLUGIN_PATH_1_0="$here/build/plugins${GST_PLUGIN_PATH_1_0:+:$GST_PLUGIN_PATH_1_0}"
exec "$here/pipelines/synthetic.sh" "$@"
