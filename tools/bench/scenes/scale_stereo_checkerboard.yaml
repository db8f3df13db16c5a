# bench_scale --mrcal: scale_stereo.yaml with a checkerboard (9 x 6 inner corners, 80 mm
# squares, centred where the AprilGrid is) instead of the AprilGrid, for mrcal, which takes
# regular grids only.
seed: 1610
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
  target_type: 'checkerboard'
  targetCols: 9
  targetRows: 6
  rowSpacingMeters: 0.08
  colSpacingMeters: 0.08
boards:
  - id: 0
    T_world_board: {rotation: [3.141592653589793, 0, 0], translation: [-0.265, 0.2, 1.1]}
trajectory:
  type: smooth
  num_frames: 2000
  start_time_ns: 1500000000000000000
  frame_period_ns: 50000000
  pivot: [0.055, 0.0, 1.1]
  rotation_amplitude: [0.3, 0.3, 0.3]
  rotation_period: [40, 32, 52]
  translation_amplitude: [0.08, 0.06, 0.1]
  translation_period: [40, 52, 34]
  rotation_step: [0.001, 0.15]
  min_visible_fraction: 0.5
image:
  blur_sigma: 0.6
  noise_sigma: 2.0
  vignetting: 0.25
  exposure: 1.0
