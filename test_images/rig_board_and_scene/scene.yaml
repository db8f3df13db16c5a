# Three-camera rig, board and scene (N-camera calibration, monocular visual
# odometry): cam0 and cam1 are the EuRoC-like stereo pair of stereo_aprilgrid
# (752x480 pinhole-radtan, EuRoC intrinsics and extrinsics, 11.0 cm baseline)
# looking forward at a Kalibr AprilGrid 6x6 (board 0, tagSize 0.07) 1 m ahead;
# cam2, a third EuRoC-like camera, looks backwards (turned 180 deg about y, its
# centre at the pair's midpoint, 10 cm behind cam0) and sees no board, only
# the textured corridor of nonoverlap_board_and_scene behind the rig (side
# walls, floor, ceiling, an end wall 4 m behind and a panel 2.2 m behind).
# Overlapping pair: 0-1 (the board); cam2 overlaps neither. The smooth
# trajectory settings of nonoverlap_board_and_scene (120 frames, 20 Hz; roll
# about the optical axis and two tilts, turning about a point 0.5 m before
# cam0, a few cm of translation) with this seed: 1.1-3.9 deg between
# consecutive frames (rotation_step, met by the 8th phase draw), medians of
# 22 / 30 / 35 deg over 10 / 15 / 20 frames. cam0 and cam1 see all of the
# board in every frame.
# Render: tools/make_test_images.sh (see test_images/README.md).
seed: 1414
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
    - [0.999997256478, 0.002312067192, 0.000376008102, -0.110073808127]
    - [-0.002317135723, 0.999898048507, 0.014089835847, 0.000399121547]
    - [-0.000343393121, -0.014090668453, 0.999900662638, -0.000853702503]
    - [0.0, 0.0, 0.0, 1.0]
  cam2:
    camera_model: pinhole
    intrinsics: [457.12, 456.48, 372.64, 251.02]
    distortion_model: radtan
    distortion_coeffs: [-0.2812, 0.0731, 0.00012, -4.1e-05]
    resolution: [752, 480]
    T_cn_cnm1:
    - [-0.999997256478, 0.002317135723, 0.000343393121, -0.0550741378]
    - [0.002312067192, 0.999898048507, -0.014090668453, -0.000156612054]
    - [-0.000376008102, -0.014089835847, -0.999900662638, -0.100889382785]
    - [0.0, 0.0, 0.0, 1.0]
target:
  targets:
    - {id: 0, target_type: 'aprilgrid', tagCols: 6, tagRows: 6, tagSize: 0.07, tagSpacing: 0.3}
boards:
  - id: 0
    # Centre at world (0.055, 0, 1.0) (before the stereo pair's midpoint), facing it.
    T_world_board: {rotation: [3.141592653589793, 0, 0], translation: [-0.2075, 0.2625, 1.0]}
# The corridor behind the rig (world = the rig's nominal pose = cam0: x right,
# y down, z forward; cam2 looks along -z). It spans x in [-1.5, 1.6],
# y in [-1.4, 1.4] and z in [-4.0, 0.6].
planes:
  - id: 0   # end wall, z = -4.0
    T_world_plane: {rotation: [0, 0, 0], translation: [-1.5, -1.4, -4.0]}
    size: [3.1, 2.8]
    texture: {seed: 11, cell_size: 0.03}
  - id: 1   # left wall (cam0's left), x = -1.5; plane x = world z, plane y = world y
    T_world_plane: {rotation: [0, -1.5707963267948966, 0], translation: [-1.5, -1.4, -4.0]}
    size: [4.6, 2.8]
    texture: {seed: 12, cell_size: 0.02}
  - id: 2   # right wall, x = 1.6
    T_world_plane: {rotation: [0, -1.5707963267948966, 0], translation: [1.6, -1.4, -4.0]}
    size: [4.6, 2.8]
    texture: {seed: 13, cell_size: 0.02}
  - id: 3   # floor, y = 1.4; plane x = world x, plane y = world z
    T_world_plane: {rotation: [1.5707963267948966, 0, 0], translation: [-1.5, 1.4, -4.0]}
    size: [3.1, 4.6]
    texture: {seed: 14, cell_size: 0.02}
  - id: 4   # ceiling, y = -1.4
    T_world_plane: {rotation: [1.5707963267948966, 0, 0], translation: [-1.5, -1.4, -4.0]}
    size: [3.1, 4.6]
    texture: {seed: 15, cell_size: 0.02}
  - id: 5   # free-standing panel, z = -2.2, in front of the end wall's left half
    T_world_plane: {rotation: [0, 0, 0], translation: [-0.9, -0.5, -2.2]}
    size: [0.8, 1.2]
    texture: {seed: 16, cell_size: 0.015}
trajectory:
  type: smooth
  num_frames: 120
  start_time_ns: 1600000000000000000
  frame_period_ns: 50000000
  pivot: [0, 0, 0.5]
  rotation_amplitude: [0.3, 0.35, 0.6]
  rotation_period: [60, 48, 78]
  translation_amplitude: [0.04, 0.03, 0.05]
  translation_period: [60, 80, 50]
  rotation_step: [0.017453292519943295, 0.06981317007977318]   # 1-4 degrees
  min_visible_fraction: 0.9
  board_cameras: [0, 1]
  boardless_cameras: [2]
  max_attempts: 50
image:
  blur_sigma: 0.5
  noise_sigma: 2.0
  vignetting: 0.25
  exposure: 1.0
