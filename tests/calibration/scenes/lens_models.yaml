# Camera models beyond radtan-4 (issue 19): four parallel cameras 6 cm apart
# before one AprilGrid, each with its own lens model:
#   cam0 pinhole-radtan5  (OpenCV's 5 coefficients, a 1080p-class lens scaled to 640x480)
#   cam1 pinhole-rational (OpenCV's rational model, strong barrel: the image corners show
#                          rays 56 degrees off axis at 0.68 of their pinhole radius)
#   cam2 omni-radtan      (Mei's model, xi > 1, with radtan distortion: xi, the focal
#                          length and k1 trade against each other, sigma(fx) about 0.5%)
#   cam3 omni-none        (Mei's model without distortion)
# The OpenCV models are Kalibr pinhole + radtan with rigcal's opencv_distortion_coeffs;
# their distortion_coeffs are the radtan stand-in that Kalibr would read.
seed: 1901
camchain:
  cam0:
    camera_model: pinhole
    intrinsics: [470.2, 469.5, 321.3, 238.6]
    distortion_model: radtan
    distortion_coeffs: [-0.3, 0.1, 0.0003, -0.0002]
    opencv_distortion_coeffs: [-0.32, 0.15, 0.0003, -0.0002, -0.045]
    resolution: [640, 480]
  cam1:
    camera_model: pinhole
    intrinsics: [400.4, 399.8, 318.7, 242.2]
    distortion_model: radtan
    distortion_coeffs: [-0.3, 0.1, 0.00015, -0.00025]
    opencv_distortion_coeffs: [0.9, 0.25, 0.00015, -0.00025, 0.004, 1.25, 0.45, 0.03]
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
  cam3:
    camera_model: omni
    intrinsics: [0.8, 600.0, 600.5, 317.4, 243.0]
    distortion_model: none
    distortion_coeffs: []
    resolution: [640, 480]
    T_cn_cnm1:
    - [1.0, 0.0, 0.0, -0.06]
    - [0.0, 1.0, 0.0, 0.0]
    - [0.0, 0.0, 1.0, 0.0]
    - [0.0, 0.0, 0.0, 1.0]
target:
  target_type: 'aprilgrid'
  tagCols: 6
  tagRows: 6
  tagSize: 0.088
  tagSpacing: 0.3
boards:
  - id: 0
    # Board centre at world (0.09, 0, 0.6), facing the rig.
    T_world_board: {rotation: [3.141592653589793, 0, 0], translation: [-0.24, 0.33, 0.6]}
    flavour: kalibr
trajectory:
  type: sweep
  num_frames: 40
  start_time_ns: 1600000000000000000
  frame_period_ns: 100000000
  pivot: [0.09, 0.0, 0.6]
  max_tilt: 0.7
  max_roll: 0.5
  translation_jitter: [0.25, 0.2, 0.3]
  min_visible_fraction: 0.4
image:
  blur_sigma: 0.6
  noise_sigma: 1.0
  vignetting: 0.2
  exposure: 1.0
