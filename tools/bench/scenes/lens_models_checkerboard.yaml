# bench_lens_models: three lenses side by side before a 9x6 checkerboard (80 mm squares),
# observed through the renderer's geometry (true corner pixels plus noise):
#   cam0 pinhole-rational (the strongly distorted lens of tests/calibration/scenes/lens_models.yaml)
#   cam1 pinhole-equi     (an OpenCV-fisheye lens, about 150 degrees across the diagonal)
#   cam2 omni-radtan      (Mei's model with radtan distortion, xi 1.1)
seed: 1903
camchain:
  cam0:
    camera_model: pinhole
    intrinsics: [400.4, 399.8, 318.7, 242.2]
    distortion_model: radtan
    distortion_coeffs: [-0.3, 0.1, 0.00015, -0.00025]
    opencv_distortion_coeffs: [0.9, 0.25, 0.00015, -0.00025, 0.004, 1.25, 0.45, 0.03]
    resolution: [640, 480]
  cam1:
    camera_model: pinhole
    intrinsics: [232.0, 231.6, 321.4, 238.7]
    distortion_model: equidistant
    distortion_coeffs: [-0.012, 0.004, -0.0006, 0.00004]
    resolution: [640, 480]
    T_cn_cnm1:
    - [1.0, 0.0, 0.0, -0.06]
    - [0.0, 1.0, 0.0, 0.0]
    - [0.0, 0.0, 1.0, 0.0]
    - [0.0, 0.0, 0.0, 1.0]
  cam2:
    camera_model: omni
    intrinsics: [1.1, 420.0, 419.2, 322.5, 239.1]
    distortion_model: radtan
    distortion_coeffs: [-0.21, 0.05, 0.0003, -0.0002]
    resolution: [640, 480]
    T_cn_cnm1:
    - [1.0, 0.0, 0.0, -0.06]
    - [0.0, 1.0, 0.0, 0.0]
    - [0.0, 0.0, 1.0, 0.0]
    - [0.0, 0.0, 0.0, 1.0]
target:
  target_type: 'checkerboard'
  targetCols: 9
  targetRows: 6
  rowSpacingMeters: 0.08
  colSpacingMeters: 0.08
boards:
  - id: 0
    # Board centre at world (0.06, 0, 0.6), facing the rig.
    T_world_board: {rotation: [3.141592653589793, 0, 0], translation: [-0.26, 0.2, 0.6]}
trajectory:
  type: sweep
  num_frames: 120
  start_time_ns: 1600000000000000000
  frame_period_ns: 100000000
  pivot: [0.06, 0.0, 0.6]
  max_tilt: 0.7
  max_roll: 0.5
  translation_jitter: [0.3, 0.2, 0.25]
  min_visible_fraction: 0.3
