# Camera chain, Kalibr camchain.yaml format (written by rigcal).
# intrinsics [fu, fv, pu, pv] and resolution [width, height] in pixels;
# T_cn_cnm1 maps points in cam(n-1)'s frame into cam(n)'s, translation in metres.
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
  T_cn_cnm1:
  - [0.9993908270190958, 0.0, 0.03489949670250099, -0.119926899242292]
  - [0.0, 1.0, 0.0, 0.0]
  - [-0.03489949670250099, 0.0, 0.9993908270190958, 0.0041879396043]
  - [0.0, 0.0, 0.0, 1.0]
