# Trust gate (same-id copies): the nonoverlap_aprilgrid rig (two cameras back to
# back), and in front of each camera a print of the SAME 6x6 AprilGrid (tag ids
# 0..35): how people set such rigs up, printing the Kalibr PDF twice. The
# dataset's target.yaml describes the one grid. Model A must not take the two
# prints for one board; Model B (one print per camera) is the right model.
seed: 1502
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
  target_type: 'aprilgrid'
  tagCols: 6
  tagRows: 6
  tagSize: 0.07
  tagSpacing: 0.3
boards:
  - id: 0
    # Before cam0 (as nonoverlap_aprilgrid's board 0); the copy before cam1 (as its board 1).
    T_world_board: {rotation: [3.141592653589793, 0, 0], translation: [-0.2625, 0.2625, 1.0]}
    copies:
      - {rotation: [0, 0, 3.141592653589793], translation: [0.3125, 0.2625, -1.2]}
trajectory:
  type: sweep
  num_frames: 30
  start_time_ns: 1500000000000000000
  frame_period_ns: 200000000
  max_tilt: 0.3
  max_roll: 0.7
  translation_jitter: [0.05, 0.05, 0.05]
  rotation_step: [0.3490658503988659, 1.0471975511965976]
  min_visible_fraction: 0.4
image:
  blur_sigma: 0.6
  noise_sigma: 2.0
  vignetting: 0.25
  exposure: 1.0
