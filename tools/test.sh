#!/usr/bin/env bash
# Quick start, step 2: build rigcal and run the whole test suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)"
