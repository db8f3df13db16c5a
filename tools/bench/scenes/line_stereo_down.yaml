# Line rig whose middle camera looks elsewhere (benchmark scene for tools/bench/bench_multicam,
# observed without rendering; not a shipped test set): a stereo bar of two 640x480
# pinhole-radtan cameras 24 cm apart (toed in 8 deg each), with a fisheye (pinhole-equi)
# between them looking straight down, as on drones that carry a stereo pair and a
# downward camera. Folders in physical order: cam0 left, cam1 middle (down), cam2 right.
# Board 0 (tags 0..35) stands 1.3 m ahead, seen by cam0 and cam2; board 1 (36..71) lies on
# the floor 0.85 m below cam1, seen by cam1 only. The chain of folder neighbours, cam0-cam1
# and cam1-cam2, has only different boards in the same frames (Models B and C), while the
# outer cameras share board 0 (Model A): the joint solution relates them directly.
seed: 4444
camchain:
  cam0:
    camera_model: pinhole
    intrinsics: [430.2, 429.8, 321.1, 239.4]
    distortion_model: radtan
    distortion_coeffs: [-0.21, 0.05, 0.0004, -0.0002]
    resolution: [640, 480]
  cam1:
    camera_model: pinhole
    intrinsics: [305.2, 304.8, 319.6, 241.3]
    distortion_model: equidistant
    distortion_coeffs: [-0.012, 0.004, -0.0006, 4e-05]
    resolution: [640, 480]
    T_cn_cnm1:
    - [0.990268068742, 0.000000000000, 0.139173100960, -0.120000000000]
    - [0.139173100960, 0.000000000000, -0.990268068742, 0.030000000000]
    - [-0.000000000000, 1.000000000000, 0.000000000000, -0.020000000000]
    - [0.000000000000, 0.000000000000, 0.000000000000, 1.000000000000]
  cam2:
    camera_model: pinhole
    intrinsics: [431.5, 431.0, 318.9, 240.8]
    distortion_model: radtan
    distortion_coeffs: [-0.205, 0.047, -0.0003, 0.0001]
    resolution: [640, 480]
    T_cn_cnm1:
    - [0.990268068742, -0.139173100960, 0.000000000000, -0.114656975220]
    - [0.000000000000, 0.000000000000, 1.000000000000, 0.020000000000]
    - [-0.139173100960, -0.990268068742, 0.000000000000, 0.046408814177]
    - [0.000000000000, 0.000000000000, 0.000000000000, 1.000000000000]
target:
  targets:
    - {id: 0, target_type: 'aprilgrid', tagCols: 6, tagRows: 6, tagSize: 0.08, tagSpacing: 0.3}
    - {id: 1, target_type: 'aprilgrid', tagCols: 6, tagRows: 6, tagSize: 0.08, tagSpacing: 0.3, tagIdOffset: 36}
boards:
  - id: 0
    # centre at world (0, 0, 1.3), facing the rig.
    T_world_board: {rotation: [3.14159265358979, 0.00000000000000, 0.00000000000000], translation: [-0.30000000000000, 0.30000000000000, 1.30000000000000]}
  - id: 1
    # centre at world (0, 0.85, 0.03) on the floor, facing up.
    T_world_board: {rotation: [1.57079632679490, 0.00000000000000, 0.00000000000000], translation: [-0.30000000000000, 0.85000000000000, -0.27000000000000]}
trajectory:
  type: sweep
  num_frames: 40
  start_time_ns: 1700000000000000000
  frame_period_ns: 200000000
  T_world_rig: {rotation: [0.00000000000000, 0.13962634015955, 0.00000000000000], translation: [-0.12, 0, 0]}
  pivot: [0.0, 0.2, 0.4]
  max_tilt: 0.3
  max_roll: 0.3
  translation_jitter: [0.15, 0.08, 0.15]
  rotation_step: [0.1, 0.6]
  min_visible_fraction: 0.5
  board_cameras: [0, 1, 2]
image:
  blur_sigma: 0.7
  noise_sigma: 2.5
  vignetting: 0.35
  exposure: 1.05
