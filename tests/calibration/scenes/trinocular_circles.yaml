# Three cameras in a row (issue 20: calibrating from observation CSVs without a target
# file): the stereo rig plus a third camera 100 mm right of cam1, before a symmetric
# 7x9 circle grid, which looks the same after a half turn (ids fixed across views).
seed: 2201
camchain:
  cam0:
    camera_model: pinhole
    intrinsics: [520.3, 519.1, 322.4, 236.8]
    distortion_model: radtan
    distortion_coeffs: [-0.17, 0.031, 0.0004, -0.0002]
    resolution: [640, 480]
  cam1:
    camera_model: pinhole
    intrinsics: [518.7, 517.9, 316.1, 241.5]
    distortion_model: radtan
    distortion_coeffs: [-0.165, 0.029, -0.0003, 0.0005]
    resolution: [640, 480]
    # cam1 120 mm to the right of cam0, turned 2 degrees towards it about y.
    T_cn_cnm1:
    - [0.999390827019096, 0.0, 0.034899496702501, -0.119926899242292]
    - [0.0, 1.0, 0.0, 0.0]
    - [-0.034899496702501, 0.0, 0.999390827019096, 0.004187939604300]
    - [0.0, 0.0, 0.0, 1.0]
  cam2:
    camera_model: pinhole
    intrinsics: [521.5, 520.6, 319.7, 238.9]
    distortion_model: radtan
    distortion_coeffs: [-0.168, 0.030, 0.0002, 0.0003]
    resolution: [640, 480]
    # cam2 100 mm to the right of cam1, parallel to it.
    T_cn_cnm1:
    - [1.0, 0.0, 0.0, -0.1]
    - [0.0, 1.0, 0.0, 0.0]
    - [0.0, 0.0, 1.0, 0.0]
    - [0.0, 0.0, 0.0, 1.0]
target:
  target_type: 'circlegrid'
  targetCols: 9
  targetRows: 7
  spacingMeters: 0.03
  asymmetricGrid: false
boards:
  - id: 0
    # Pattern centre (0.12, 0.09) at world (0.11, 0, 0.7), facing the rig.
    T_world_board: {rotation: [3.141592653589793, 0, 0], translation: [-0.01, 0.09, 0.7]}
    margin: 0.03
trajectory:
  type: sweep
  num_frames: 40
  start_time_ns: 1500000000000000000
  frame_period_ns: 100000000
  pivot: [0.11, 0.0, 0.7]
  max_tilt: 0.55
  max_roll: 0.6
  translation_jitter: [0.1, 0.06, 0.15]
  min_visible_fraction: 1.0
image:
  blur_sigma: 0.8
  noise_sigma: 1.0
  vignetting: 0.2
  exposure: 1.1
