#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Installs the Debian 12 packages gst-mcvolume needs to build, test and run,
# only those that are missing. Run as root (or with sudo available).
# Sourced (scripts/fuzz.sh), it only defines missing_packages and
# install_packages, for other package lists.
set -euo pipefail

PACKAGES=(
  build-essential pkg-config meson ninja-build
  libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev
  gstreamer1.0-tools gstreamer1.0-plugins-base gstreamer1.0-plugins-base-apps gstreamer1.0-plugins-good
  libopencv-dev libeigen3-dev libjson-glib-dev
  libgtest-dev libbenchmark-dev
  clang-format-14 mkvtoolnix
  python3-gi python3-gst-1.0 gir1.2-gstreamer-1.0
  mosquitto mosquitto-clients libmosquitto-dev libsqlite3-dev sqlite3 openssl
)

# missing_packages PACKAGE...: sets the array `missing` to those of the
# packages that are not installed.
missing_packages() {
  missing=()
  local p
  for p in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
}

# install_packages NAME PACKAGE...: installs the packages with apt-get,
# through sudo when not root (without either it exits); NAME begins the
# messages.
install_packages() {
  local name=$1
  shift
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "$name: need root to install: $*" >&2; exit 1; }
    sudo="sudo"
  fi
  echo "$name: installing $*"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "$@"
}

[ "${BASH_SOURCE[0]}" = "$0" ] || return 0

missing_packages "${PACKAGES[@]}"
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
install_packages deps "${missing[@]}"
