#!/usr/bin/env bash
# Regenerates the rendered datasets in test_images/ (bit-identical on every
# run: renders are seeded and independent of the thread count).
#   tools/make_test_images.sh            # uses build/rigcal render
#   RIGCAL="path/to/rigcal render" tools/make_test_images.sh
# Each set is rendered from test_images/<set>/scene.yaml into test_images/<set>/,
# keeping only the first N frames of the scene's trajectory (the frame counts
# below; tests render more frames at test time when they need them).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -n "${RIGCAL:-}" ]; then
  render=($RIGCAL)
else
  render=(build/rigcal render)
fi
if ! "${render[@]}" --help >/dev/null 2>&1; then
  echo "make_test_images.sh: '${render[*]}' does not run; build rigcal first (tools/build.sh)" \
       "or set RIGCAL='path/to/rigcal render'" >&2
  exit 2
fi
declare -A frames=(
  [stereo_aprilgrid]=6
  [stereo_checkerboard]=6
  [nonoverlap_aprilgrid]=5
  [degenerate_translation]=5
  [fisheye_aprilgrid]=6
  [nonoverlap_board_and_scene]=4
  [surround_aprilgrid]=1
  [line_mixed]=1
  [rig_board_and_scene]=1
)
for set in stereo_aprilgrid stereo_checkerboard nonoverlap_aprilgrid degenerate_translation fisheye_aprilgrid \
           nonoverlap_board_and_scene surround_aprilgrid line_mixed rig_board_and_scene; do
  "${render[@]}" "test_images/$set/scene.yaml" --out "test_images/$set" \
    --frames "${frames[$set]}" --threads 2 --force
done
du -sh test_images
