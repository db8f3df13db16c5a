# Camera chain, Kalibr camchain.yaml format (written by rigcal).
# intrinsics [fu, fv, pu, pv] and resolution [width, height] in pixels;
# T_cn_cnm1 maps points in cam(n-1)'s frame into cam(n)'s, translation in metres.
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
