#!/usr/bin/env bash
# Installs everything rigcal needs to build and test, from Debian 12 packages.
# Idempotent and non-interactive; run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libopencv-dev          # OpenCV 4.6 incl. contrib (aruco)
  libapriltag-dev        # apriltag 3.3
  libeigen3-dev          # Eigen 3.4
  libceres-dev           # Ceres 2.1
  libcli11-dev           # CLI11
  libyaml-cpp-dev        # yaml-cpp 0.7
  nlohmann-json3-dev     # JSON output
  libgtest-dev libgmock-dev  # GoogleTest / GoogleMock
  libplplot-dev plplot-driver-cairo  # report plots (cairo PNG device, headless)
  chromium                # the report test opens report.html headless
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
