#!/usr/bin/env bash
# Quick start, step 1: install the dependencies, build rigcal and run its main job
# on a shipped dataset.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
tools/build.sh
build/rigcal --help
build/rigcal inspect ../shared/data/sourishg_stereo_9x6 2>/dev/null ||
  build/rigcal inspect test_images/"$(ls test_images | head -1)"
