# Asymmetric circle grid stereo set (issue 20): the stereo_checkerboard rig before an
# 11-row asymmetric grid of 6 circles per row (OpenCV acircles layout).
seed: 2101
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
target:
  target_type: 'circlegrid'
  targetCols: 6
  targetRows: 11
  spacingMeters: 0.025
  asymmetricGrid: true
boards:
  - id: 0
    # Pattern centre (0.1375, 0.125) at world (0.06, 0, 0.6), facing the rig.
    T_world_board: {rotation: [3.141592653589793, 0, 0], translation: [-0.0775, 0.125, 0.6]}
    margin: 0.03
trajectory:
  type: sweep
  num_frames: 50
  start_time_ns: 1500000000000000000
  frame_period_ns: 100000000
  pivot: [0.06, 0.0, 0.6]
  max_tilt: 0.55
  max_roll: 0.6
  translation_jitter: [0.1, 0.06, 0.15]
  min_visible_fraction: 1.0
image:
  blur_sigma: 0.8
  noise_sigma: 1.0
  vignetting: 0.2
  exposure: 1.1
