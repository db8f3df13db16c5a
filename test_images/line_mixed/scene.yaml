# Line rig with mixed camera models (N-camera calibration): three 640x480
# cameras 15 cm apart along x. cam0 (pinhole-radtan, about 80 deg horizontal
# field of view) on the left, toed out 25 deg to the left; cam1 in the middle, a
# pinhole-equi fisheye (about 150 deg diagonal) looking straight ahead; cam2
# (pinhole-radtan) on the right, toed out 25 deg to the right. World = cam1's
# nominal frame (the rig frame is cam0, at T_world_rig). Three Kalibr AprilGrids
# 6x6: board 0 (tags 0..35) 1 m from cam1 at -25 deg of yaw, seen by cam0 and
# cam1; board 1 (36..71) at +25 deg, seen by cam1 and cam2; board 2 (72..107)
# 1.6 m straight ahead, seen by cam1 and, at the inner edges of their views and
# partly hidden by boards 0 and 1, by cam0 and cam2. Every pair overlaps: the
# graph is a triangle. The rig sweeps about a point 0.9 m ahead of cam1.
# Render: tools/make_test_images.sh (see test_images/README.md).
seed: 2222
camchain:
  cam0:   # left, toed out
    camera_model: pinhole
    intrinsics: [432.1, 431.6, 322.4, 238.9]
    distortion_model: radtan
    distortion_coeffs: [-0.21, 0.05, 0.0004, -0.0002]
    resolution: [640, 480]
  cam1:   # centre, fisheye
    camera_model: pinhole
    intrinsics: [305.2, 304.8, 319.6, 241.3]
    distortion_model: equidistant
    distortion_coeffs: [-0.012, 0.004, -0.0006, 4e-05]
    resolution: [640, 480]
    T_cn_cnm1:
    - [0.906307787037, 0.0, -0.422618261741, -0.15]
    - [0.0, 1.0, 0.0, 0.004]
    - [0.422618261741, 0.0, 0.906307787037, 0.002]
    - [0.0, 0.0, 0.0, 1.0]
  cam2:   # right, toed out
    camera_model: pinhole
    intrinsics: [429.8, 429.5, 318.7, 241.6]
    distortion_model: radtan
    distortion_coeffs: [-0.205, 0.047, -0.0003, 0.0001]
    resolution: [640, 480]
    T_cn_cnm1:
    - [0.906307787037, 0.0, -0.422618261741, -0.135523549794]
    - [0.0, 1.0, 0.0, 0.003]
    - [0.422618261741, 0.0, 0.906307787037, -0.064299047048]
    - [0.0, 0.0, 0.0, 1.0]
target:
  targets:
    - {id: 0, target_type: 'aprilgrid', tagCols: 6, tagRows: 6, tagSize: 0.08, tagSpacing: 0.3}
    - {id: 1, target_type: 'aprilgrid', tagCols: 6, tagRows: 6, tagSize: 0.08, tagSpacing: 0.3, tagIdOffset: 36}
    - {id: 2, target_type: 'aprilgrid', tagCols: 6, tagRows: 6, tagSize: 0.08, tagSpacing: 0.3, tagIdOffset: 72}
boards:
  - id: 0
    # centre at world (-0.4226, 0, 0.9063), -25 deg of yaw, facing cam1: seen by cam0 and cam1.
    T_world_board: {rotation: [3.06712436369703, 0, 0.679965101093755], translation: [-0.694510597851694, 0.3, 0.77952230851444]}
  - id: 1
    # centre at world (0.4226, 0, 0.9063), +25 deg of yaw, facing cam1: seen by cam1 and cam2.
    T_world_board: {rotation: [3.06712436369703, 0, -0.679965101093755], translation: [0.150725925629704, 0.3, 1.03309326555886]}
  - id: 2
    # centre at world (0, 0, 1.6), facing cam1: seen by cam1 and, at the inner edges of
    # their views, by cam0 and cam2 (the outer cameras' partial overlap).
    T_world_board: {rotation: [3.141592653589793, 0, 0], translation: [-0.3, 0.3, 1.6]}
trajectory:
  type: sweep
  num_frames: 40
  start_time_ns: 1700000000000000000
  frame_period_ns: 200000000
  T_world_rig: {rotation: [0, -0.436332312998582, 0], translation: [-0.15, 0.004, 0.002]}
  pivot: [0.0, 0.0, 0.9]
  max_tilt: 0.35
  max_roll: 0.4
  translation_jitter: [0.1, 0.08, 0.15]
  rotation_step: [0.1, 0.7]
  min_visible_fraction: 0.6
  board_cameras: [0, 1, 2]
image:
  blur_sigma: 0.7
  noise_sigma: 2.5
  vignetting: 0.35
  exposure: 1.05
