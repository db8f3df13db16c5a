# Camera chain, Kalibr camchain.yaml format (written by rigcal).
# intrinsics [fu, fv, pu, pv] and resolution [width, height] in pixels;
# T_cn_cnm1 maps points in cam(n-1)'s frame into cam(n)'s, translation in metres.
cam0:
  camera_model: pinhole
  intrinsics: [250.0, 249.6, 320.3, 199.6]
  distortion_model: radtan
  distortion_coeffs: [-0.08, 0.01, 0.0003, -0.0002]
  resolution: [640, 400]
cam1:
  camera_model: pinhole
  intrinsics: [251.2, 250.9, 318.8, 201.2]
  distortion_model: radtan
  distortion_coeffs: [-0.077, 0.0095, -0.0002, 0.0001]
  resolution: [640, 400]
  T_cn_cnm1:
  - [-1.0, 0.0, 0.0, 0.0]
  - [0.0, 1.0, 0.0, 0.0]
  - [0.0, 0.0, -1.0, -0.24]
  - [0.0, 0.0, 0.0, 1.0]
cam2:
  camera_model: pinhole
  intrinsics: [249.1, 249.4, 321.5, 198.7]
  distortion_model: radtan
  distortion_coeffs: [-0.082, 0.0104, 0.0001, 0.0003]
  resolution: [640, 400]
  T_cn_cnm1:
  - [2.220446049250313e-16, -0.0, -1.0, -0.12]
  - [0.0, 1.0, -0.0, 0.0]
  - [1.0, 0.0, 2.220446049250313e-16, -0.12]
  - [0.0, 0.0, 0.0, 1.0]
cam3:
  camera_model: pinhole
  intrinsics: [250.6, 250.3, 319.4, 200.8]
  distortion_model: radtan
  distortion_coeffs: [-0.079, 0.01, -0.0003, -0.0001]
  resolution: [640, 400]
  T_cn_cnm1:
  - [-1.0, 0.0, 0.0, 0.0]
  - [0.0, 1.0, 0.0, 0.0]
  - [0.0, 0.0, -1.0, -0.24]
  - [0.0, 0.0, 0.0, 1.0]
