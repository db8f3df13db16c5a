# Degenerate motion for Models B and C: the nonoverlap_aprilgrid rig and boards,
# the rig only translating (no rotation between any two frames), so the
# extrinsic rotation is unobservable from motion. Each camera sees only its own
# board. Render: tools/make_test_images.sh (see test_images/README.md).
seed: 404
camchain:
  cam0:
    camera_model: pinhole
    intrinsics: [458.654, 457.296, 367.215, 248.375]
    distortion_model: radtan
    distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
    resolution: [752, 480]
  cam1:
    camera_model: pinhole
    intrinsics: [457.587, 456.134, 379.999, 255.238]
    distortion_model: radtan
    distortion_coeffs: [-0.28368365, 0.07451284, -0.00010473, -3.555e-05]
    resolution: [752, 480]
    T_cn_cnm1:
    - [-1.0, 0.0, 0.0, 0.05]
    - [0.0, 1.0, 0.0, 0.0]
    - [0.0, 0.0, -1.0, -0.1]
    - [0.0, 0.0, 0.0, 1.0]
target:
  targets:
    - {id: 0, target_type: 'aprilgrid', tagCols: 6, tagRows: 6, tagSize: 0.07, tagSpacing: 0.3}
    - {id: 1, target_type: 'aprilgrid', tagCols: 6, tagRows: 6, tagSize: 0.07, tagSpacing: 0.3,
       tagIdOffset: 36}
boards:
  - id: 0
    # Centre at world (0, 0, 1.0), facing cam0.
    T_world_board: {rotation: [3.141592653589793, 0, 0], translation: [-0.2625, 0.2625, 1.0]}
  - id: 1
    # Centre at world (0.05, 0, -1.2), facing cam1, upright in cam1's image.
    T_world_board: {rotation: [0, 0, 3.141592653589793], translation: [0.3125, 0.2625, -1.2]}
trajectory:
  type: sweep
  num_frames: 30
  start_time_ns: 1700000000000000000
  frame_period_ns: 200000000
  max_tilt: 0.0
  max_roll: 0.0
  translation_jitter: [0.2, 0.12, 0.2]
  min_visible_fraction: 0.4
image:
  blur_sigma: 0.5
  noise_sigma: 2.0
  vignetting: 0.25
  exposure: 1.0
