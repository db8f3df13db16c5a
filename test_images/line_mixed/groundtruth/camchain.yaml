# Camera chain, Kalibr camchain.yaml format (written by rigcal).
# intrinsics [fu, fv, pu, pv] and resolution [width, height] in pixels;
# T_cn_cnm1 maps points in cam(n-1)'s frame into cam(n)'s, translation in metres.
cam0:
  camera_model: pinhole
  intrinsics: [432.1, 431.6, 322.4, 238.9]
  distortion_model: radtan
  distortion_coeffs: [-0.21, 0.05, 0.0004, -0.0002]
  resolution: [640, 480]
cam1:
  camera_model: pinhole
  intrinsics: [305.2, 304.8, 319.6, 241.3]
  distortion_model: equidistant
  distortion_coeffs: [-0.012, 0.004, -0.0006, 4.0e-05]
  resolution: [640, 480]
  T_cn_cnm1:
  - [0.9063077870365974, -0.0, -0.42261826174081224, -0.15]
  - [0.0, 1.0, -0.0, 0.004]
  - [0.42261826174081224, 0.0, 0.9063077870365974, 0.002]
  - [0.0, 0.0, 0.0, 1.0]
cam2:
  camera_model: pinhole
  intrinsics: [429.8, 429.5, 318.7, 241.6]
  distortion_model: radtan
  distortion_coeffs: [-0.205, 0.047, -0.0003, 0.0001]
  resolution: [640, 480]
  T_cn_cnm1:
  - [0.9063077870365974, -0.0, -0.42261826174081224, -0.135523549794]
  - [0.0, 1.0, -0.0, 0.003]
  - [0.42261826174081224, 0.0, 0.9063077870365974, -0.064299047048]
  - [0.0, 0.0, 0.0, 1.0]
