# Surround rig (N-camera calibration): four 640x400 pinhole-radtan cameras
# (fx 250, about 110 deg horizontal field of view with the barrel distortion)
# 90 degrees apart in yaw, each 12 cm from the rig centre (world (0, 0, -0.12)),
# looking outward and horizontally. Folders: cam0 = front, cam1 = back, cam2 =
# left, cam3 = right, so the consecutive pairs cam0-cam1 and cam2-cam3 share
# no board. Four Kalibr AprilGrids 6x6 (tag ids 0..35, 36..71, 72..107,
# 108..143) stand 1.2 m from the centre at the corners, 45 degrees between
# neighbouring cameras, each facing the centre: board 0 front-right (cam0,
# cam3), board 1 back-right (cam1, cam3), board 2 back-left (cam1, cam2),
# board 3 front-left (cam0, cam2). Overlapping pairs: 0-2, 0-3, 1-2, 1-3. The
# rig turns about its centre (yaw/pitch up to 0.3 rad, roll about cam0's axis
# up to 0.35 rad, 9-33 deg between consecutive frames) and moves up to 30 cm
# toward and away from the boards (8 cm vertically): without that change of
# distance, a camera's focal length and its position along its optical axis
# trade off, and the calibrated intrinsics' errors dominate the rig's.
# (640x400 rather than 640x480 keeps test_images/ under its size cap.)
# Render: tools/make_test_images.sh (see test_images/README.md).
seed: 1111
camchain:
  cam0:   # front
    camera_model: pinhole
    intrinsics: [250, 249.6, 320.3, 199.6]
    distortion_model: radtan
    distortion_coeffs: [-0.08, 0.01, 0.0003, -0.0002]
    resolution: [640, 400]
  cam1:   # back
    camera_model: pinhole
    intrinsics: [251.2, 250.9, 318.8, 201.2]
    distortion_model: radtan
    distortion_coeffs: [-0.077, 0.0095, -0.0002, 0.0001]
    resolution: [640, 400]
    T_cn_cnm1:
    - [-1.0, 0.0, 0.0, 0.0]
    - [0.0, 1.0, 0.0, 0.0]
    - [0.0, 0.0, -1.0, -0.24]
    - [0.0, 0.0, 0.0, 1.0]
  cam2:   # left
    camera_model: pinhole
    intrinsics: [249.1, 249.4, 321.5, 198.7]
    distortion_model: radtan
    distortion_coeffs: [-0.082, 0.0104, 0.0001, 0.0003]
    resolution: [640, 400]
    T_cn_cnm1:
    - [0.0, 0.0, -1.0, -0.12]
    - [0.0, 1.0, 0.0, 0.0]
    - [1.0, 0.0, 0.0, -0.12]
    - [0.0, 0.0, 0.0, 1.0]
  cam3:   # right
    camera_model: pinhole
    intrinsics: [250.6, 250.3, 319.4, 200.8]
    distortion_model: radtan
    distortion_coeffs: [-0.079, 0.01, -0.0003, -0.0001]
    resolution: [640, 400]
    T_cn_cnm1:
    - [-1.0, 0.0, 0.0, 0.0]
    - [0.0, 1.0, 0.0, 0.0]
    - [0.0, 0.0, -1.0, -0.24]
    - [0.0, 0.0, 0.0, 1.0]
target:
  targets:
    - {id: 0, target_type: 'aprilgrid', tagCols: 6, tagRows: 6, tagSize: 0.1, tagSpacing: 0.3}
    - {id: 1, target_type: 'aprilgrid', tagCols: 6, tagRows: 6, tagSize: 0.1, tagSpacing: 0.3, tagIdOffset: 36}
    - {id: 2, target_type: 'aprilgrid', tagCols: 6, tagRows: 6, tagSize: 0.1, tagSpacing: 0.3, tagIdOffset: 72}
    - {id: 3, target_type: 'aprilgrid', tagCols: 6, tagRows: 6, tagSize: 0.1, tagSpacing: 0.3, tagIdOffset: 108}
boards:
  - id: 0
    # front-right corner: centre at world (0.8485, 0, 0.7285), facing the rig centre.
    T_world_board: {rotation: [2.90245315213943, 0, -1.20223545976869], translation: [0.583363094478902, 0.375, 0.993693180368812]}
  - id: 1
    # back-right corner: centre at world (0.8485, 0, -0.9685), facing the rig centre.
    T_world_board: {rotation: [-1.20223545976869, 0, 2.90245315213943], translation: [1.11369318036881, 0.375, -0.703363094478902]}
  - id: 2
    # back-left corner: centre at world (-0.8485, 0, -0.9685), facing the rig centre.
    T_world_board: {rotation: [1.20223545976869, 0, 2.90245315213943], translation: [-0.583363094478902, 0.375, -1.23369318036881]}
  - id: 3
    # front-left corner: centre at world (-0.8485, 0, 0.7285), facing the rig centre.
    T_world_board: {rotation: [2.90245315213943, 0, 1.20223545976869], translation: [-1.11369318036881, 0.375, 0.463363094478902]}
trajectory:
  type: sweep
  num_frames: 40
  start_time_ns: 1700000000000000000
  frame_period_ns: 200000000
  pivot: [0.0, 0.0, -0.12]
  max_tilt: 0.3
  max_roll: 0.35
  translation_jitter: [0.3, 0.08, 0.3]
  rotation_step: [0.1, 0.6]
  min_visible_fraction: 0.5
  board_cameras: [0, 1, 2, 3]
image:
  blur_sigma: 0.6
  noise_sigma: 2.5
  vignetting: 0.3
  exposure: 1.0
