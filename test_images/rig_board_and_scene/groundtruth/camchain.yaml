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
  - [0.9999972564778397, 0.002312067192071495, 0.00037600810239592805, -0.110073808127]
  - [-0.0023171357229221446, 0.9998980485068698, 0.014089835846983367, 0.000399121547]
  - [-0.00034339312060497663, -0.014090668453012656, 0.9999006626379002, -0.000853702503]
  - [0.0, 0.0, 0.0, 1.0]
cam2:
  camera_model: pinhole
  intrinsics: [457.12, 456.48, 372.64, 251.02]
  distortion_model: radtan
  distortion_coeffs: [-0.2812, 0.0731, 0.00012, -4.1e-05]
  resolution: [752, 480]
  T_cn_cnm1:
  - [-0.9999972564778399, 0.0023171357229222695, 0.00034339312060517005, -0.0550741378]
  - [0.0023120671920716174, 0.9998980485068698, -0.014090668453012468, -0.000156612054]
  - [-0.00037600810239612277, -0.01408983584698318, -0.9999006626379006, -0.100889382785]
  - [0.0, 0.0, 0.0, 1.0]
