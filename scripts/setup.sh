#!/usr/bin/env bash
# Install the Debian packages marsadcs needs to build, test and run, when any is missing.
# Idempotent and quiet when everything is already there.
set -euo pipefail
PKGS=(
  build-essential cmake pkg-config git
  libeigen3-dev libosmesa6-dev libglm-dev libstb-dev libimgui-dev libpng-dev zlib1g-dev
  catch2 libcli11-dev libtomlplusplus-dev libboost-dev
  fonts-dejavu-core ffmpeg
  libopenmpi-dev openmpi-bin
  ccache
  python3-dev python3-numpy pybind11-dev python3-pytest python3-png python3-matplotlib
)
# Optional extras: a real Mars map and a browser for the report test.
EXTRA=(openuniverse-common chromium nodejs)
missing=()
for p in "${PKGS[@]}" "${EXTRA[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "setup: installing ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq >/dev/null
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
