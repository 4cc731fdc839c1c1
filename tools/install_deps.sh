#!/bin/sh
# Installs the Debian packages cfsim needs, if any is missing (Debian 12, as root or with sudo):
# the build's libraries and every Python module the tools import (tools/*.py).
set -e
pkgs="cmake ninja-build g++ libeigen3-dev libyaml-cpp-dev libspdlog-dev libfmt-dev libvtk9-dev libgtest-dev \
libcli11-dev nlohmann-json3-dev python3-matplotlib python3-numpy python3-yaml python3-vtk9"
missing=""
for p in $pkgs; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"; done
[ -z "$missing" ] && exit 0
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
echo "installing:$missing" >&2
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing
