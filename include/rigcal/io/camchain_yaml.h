// Reading and writing Kalibr camchain.yaml files (README, "Conventions"):
//
//   cam0:
//     camera_model: pinhole                  # or omni, ds, eucm
//     intrinsics: [fu, fv, pu, pv]           # pixels; omni [xi, fu, fv, pu, pv],
//                                            # ds [xi, alpha, ...], eucm [alpha, beta, ...]
//     distortion_model: radtan               # or equidistant, none
//     distortion_coeffs: [k1, k2, r1, r2]    # equidistant: [k1, k2, k3, k4]; none: []
//     opencv_distortion_coeffs: [k1, k2, p1, p2, k3, k4, k5, k6]  # rigcal extension, below
//     resolution: [width, height]            # pixels
//   cam1:
//     ...
//     T_cn_cnm1:                             # T_cam1_cam0: maps cam0 points into cam1
//     - [r11, r12, r13, tx]                  # metres
//     - [r21, r22, r23, ty]
//     - [r31, r32, r33, tz]
//     - [0.0, 0.0, 0.0, 1.0]
//
//     rostopic: /cam1/image_raw              # read and written (Kalibr's tools need it)
//
// opencv_distortion_coeffs (optional, pinhole + radtan only) carries OpenCV's
// 5- or 8-coefficient distortion (rigcal's pinhole-radtan5 and
// pinhole-rational), which Kalibr has no name for. Kalibr ignores the key and
// reads distortion_coeffs, which rigcal then writes as the radtan
// approximation of the full model; rigcal reads the full one.
//
// On read, Kalibr's other per-camera keys cam_overlaps, T_cam_imu and
// timeshift_cam_imu are accepted and ignored; any other key is an error.
// T_cn_cnm1 is optional (a camchain may give intrinsics only) but only for
// cameras n >= 1.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "rigcal/geometry/rigid3.h"

namespace rigcal {

// One camera's intrinsics as Kalibr writes them. Bridged to rigcal::Camera
// (camera/camera.h) outside this module.
struct CameraIntrinsics {
  std::string camera_model = "pinhole";  // "pinhole", "omni", "ds" or "eucm"
  std::string distortion_model = "radtan";  // "radtan", "equidistant" or "none"
  // [fu, fv, pu, pv] (pixels) after the model's own parameters: omni [xi, ...],
  // ds [xi, alpha, ...], eucm [alpha, beta, ...] (Kalibr's layout).
  std::vector<double> intrinsics = {0.0, 0.0, 0.0, 0.0};
  // radtan: [k1, k2, r1, r2] (= OpenCV k1, k2, p1, p2); equidistant: [k1, k2, k3, k4]; none: [].
  std::vector<double> distortion_coeffs = {0.0, 0.0, 0.0, 0.0};
  // Empty, or OpenCV's [k1, k2, p1, p2, k3] / [k1, k2, p1, p2, k3, k4, k5, k6]
  // (the extension above); then distortion_coeffs is their radtan approximation.
  std::vector<double> opencv_distortion_coeffs;
  // Written as a comment beside opencv_distortion_coeffs when >= 0: how far
  // (pixels, over the image) the radtan approximation lands from the full model.
  double radtan_approximation_px = -1.0;
  int width = 0;   // pixels, > 0
  int height = 0;  // pixels, > 0

  // Throws InputError (empty file; field = the camchain key, e.g.
  // "distortion_coeffs") for an unsupported camera_model / distortion_model
  // pair, list lengths other than the pair's layout, opencv_distortion_coeffs
  // other than 5 or 8 values or beside anything but pinhole + radtan,
  // non-finite values, non-positive focal lengths or resolution.
  void Check() const;
};

struct CamchainCamera {
  CameraIntrinsics intrinsics;
  // T_cam(n)_cam(n-1): maps points in cam(n-1)'s frame into cam(n)'s. Must be
  // empty for cam0; may be empty for n >= 1 when the extrinsics are unknown.
  std::optional<Rigid3> T_cn_cnm1;
  // Kalibr's cam_overlaps: the cameras that see a board together with this one. Written when
  // set; ignored on read.
  std::optional<std::vector<int>> cam_overlaps;
  // Kalibr's rostopic (its camera-IMU tools require one per camera). Read, and written when set.
  std::optional<std::string> rostopic;
};

struct Camchain {
  std::vector<CamchainCamera> cameras;  // cameras[n] is "camn"

  // True when every camera n >= 1 has T_cn_cnm1.
  bool HasAllExtrinsics() const;
  // Throws InputError (empty file; field e.g. "cam1.resolution") when a
  // camera fails CameraIntrinsics::Check(), cam0 has T_cn_cnm1, a translation
  // is not finite, or the chain is empty.
  void Check() const;
};

// Reads the camchain at `path`. Throws InputError naming the file, the key
// (e.g. "cam1.T_cn_cnm1") and what is expected for: YAML syntax errors (with
// yaml-cpp's line and column), a top level that is not cam0, cam1, ...
// numbered contiguously from cam0, missing or unknown keys, wrong types,
// intrinsics that are not 4 numbers, distortion_coeffs that are not 4
// numbers, a resolution that is not 2 positive integers, and a T_cn_cnm1
// that is not a 4x4 rigid transform (rotation orthonormal with determinant +1
// within 1e-6, last row exactly 0 0 0 1).
Camchain ReadCamchainYaml(const std::string& path);

// Same, from YAML text; `source_name` is used as the file name in errors.
Camchain ParseCamchainYaml(const std::string& yaml_text, const std::string& source_name);

// Serialises the chain in Kalibr's layout. Every number is written with the
// shortest decimal form that reads back to the same double (at most 17
// significant digits, always with a '.' so that PyYAML/Kalibr read a float),
// so Parse(ToString(c)) reproduces intrinsics, distortion, resolution and
// translations bit-exactly. T_cn_cnm1 is written as rotation.ToMatrix();
// reading turns the matrix back into a quaternion, so the rotation returns to
// within rounding (~1e-16), not bit-exactly. Throws InputError when `chain`
// fails Check().
std::string CamchainYamlToString(const Camchain& chain);

// Writes CamchainYamlToString(chain) to `path` atomically (WriteFileAtomically).
// Throws InputError when the chain is invalid or the file cannot be written.
void WriteCamchainYaml(const std::string& path, const Camchain& chain);

}  // namespace rigcal

#include "rigcal/camera/camera.h"

namespace rigcal {

// Converts camchain intrinsics to a run-time Camera (model from
// camera_model + distortion_model). Throws InputError naming `file` when the
// model is unsupported or the values fail Camera::Check().
Camera ToCamera(const CameraIntrinsics& intrinsics, const std::string& file = "");
// Converts a Camera to camchain intrinsics (Kalibr model names).
CameraIntrinsics FromCamera(const Camera& camera);

}  // namespace rigcal
