# Camera chain, Kalibr camchain.yaml format (written by rigcal).
# intrinsics [fu, fv, pu, pv] and resolution [width, height] in pixels;
# T_cn_cnm1 maps points in cam(n-1)'s frame into cam(n)'s, translation in metres.
cam0:
  camera_model: pinhole
  intrinsics: [330.0, 329.5, 376.2, 240.7]
  distortion_model: equidistant
  distortion_coeffs: [-0.01, 0.003, -0.0005, 3.0e-05]
  resolution: [752, 480]
