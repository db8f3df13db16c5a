# 200-degree fisheye stereo pair (issue 19): cam0 double sphere, cam1 extended
# unified, 640x640 each (100 degrees off axis lands 287-306 px from the centre,
# inside the image), 10 cm apart and turned 15 degrees towards each other, before a 5x4
# AprilGrid of 13 cm tags at 0.45-0.75 m that the sweep carries out to the edge of the view.
seed: 1902
camchain:
  cam0:
    camera_model: ds
    intrinsics: [-0.18, 0.59, 147.0, 147.2, 319.5, 321.0]
    distortion_model: none
    distortion_coeffs: []
    resolution: [640, 640]
  cam1:
    camera_model: eucm
    intrinsics: [0.635, 1.04, 170.1, 170.3, 319.3, 320.6]
    distortion_model: none
    distortion_coeffs: []
    resolution: [640, 640]
    T_cn_cnm1:
    - [0.965925826289068, 0.0, 0.258819045102521, -0.096592582628907]
    - [0.0, 1.0, 0.0, 0.0]
    - [-0.258819045102521, 0.0, 0.965925826289068, 0.025881904510252]
    - [0.0, 0.0, 0.0, 1.0]
target:
  target_type: 'aprilgrid'
  tagCols: 5
  tagRows: 4
  tagSize: 0.13
  tagSpacing: 0.3
boards:
  - id: 0
    # Board centre at world (0.05, 0, 0.6), facing the rig.
    T_world_board: {rotation: [3.141592653589793, 0, 0], translation: [-0.353, 0.3185, 0.6]}
    flavour: kalibr
trajectory:
  type: sweep
  num_frames: 40
  start_time_ns: 1600000000000000000
  frame_period_ns: 100000000
  pivot: [0.05, 0.0, 0.15]
  max_tilt: 1.3
  max_roll: 0.6
  translation_jitter: [0.1, 0.1, 0.15]
  min_visible_fraction: 0.5
image:
  blur_sigma: 0.6
  noise_sigma: 1.0
  vignetting: 0.2
  exposure: 1.0
