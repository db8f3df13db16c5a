#!/usr/bin/env bash
# Quick start, step 1: install the dependencies, build rigcal and run its main job:
# calibrate the shipped stereo AprilGrid dataset and print the report.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
tools/build.sh
build/rigcal calibrate test_images/stereo_aprilgrid --out build/quickstart
