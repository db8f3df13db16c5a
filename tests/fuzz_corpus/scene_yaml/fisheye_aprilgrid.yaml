# One wide-angle pinhole-equi (Kannala-Brandt) camera, 752x480, about 150
# degrees diagonal field of view, in front of a Kalibr AprilGrid 6x6; the
# board sweeps out to the strongly distorted periphery.
# Render: tools/make_test_images.sh (see test_images/README.md).
seed: 505
camchain:
  cam0:
    camera_model: pinhole
    intrinsics: [330.0, 329.5, 376.2, 240.7]
    distortion_model: equidistant
    distortion_coeffs: [-0.01, 0.003, -0.0005, 0.00003]
    resolution: [752, 480]
target:
  target_type: 'aprilgrid'
  tagCols: 6
  tagRows: 6
  tagSize: 0.088
  tagSpacing: 0.3
boards:
  - id: 0
    T_world_board: {rotation: [3.141592653589793, 0, 0], translation: [-0.33, 0.33, 0.8]}
trajectory:
  type: sweep
  num_frames: 30
  start_time_ns: 1800000000000000000
  frame_period_ns: 50000000
  pivot: [0.0, 0.0, 0.8]
  max_tilt: 0.7
  max_roll: 0.6
  translation_jitter: [0.35, 0.22, 0.2]
  min_visible_fraction: 0.7
image:
  blur_sigma: 0.7
  noise_sigma: 2.5
  vignetting: 0.4
  exposure: 1.05
