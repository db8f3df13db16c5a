# Trust gate (intrinsics): the stereo_aprilgrid rig and board, but the rig only
# translates, so each camera sees the board under one fixed orientation: focal
# length and distance cannot be told apart, the intrinsics are unobservable.
# With the true intrinsics given, Model A is well posed and Model C (no rotation)
# is unobservable.
seed: 1501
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
target:
  target_type: 'aprilgrid'
  tagCols: 6
  tagRows: 6
  tagSize: 0.088
  tagSpacing: 0.3
boards:
  - id: 0
    T_world_board: {rotation: [3.141592653589793, 0, 0], translation: [-0.275, 0.33, 1.1]}
trajectory:
  type: sweep
  num_frames: 30
  start_time_ns: 1500000000000000000
  frame_period_ns: 50000000
  pivot: [0.055, 0.0, 1.1]
  max_tilt: 0.0
  max_roll: 0.0
  translation_jitter: [0.15, 0.1, 0.3]
  min_visible_fraction: 0.6
image:
  blur_sigma: 0.6
  noise_sigma: 2.0
  vignetting: 0.25
  exposure: 1.0
