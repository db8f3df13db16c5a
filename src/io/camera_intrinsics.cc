// Bridges camchain.yaml intrinsics and run-time cameras.
#include "rigcal/camera/camera.h"
#include "rigcal/io/camchain_yaml.h"

namespace rigcal {

Camera ToCamera(const CameraIntrinsics& intrinsics, const std::string& file) {
  Camera camera;
  camera.model_id =
      ParseKalibrCameraModel(intrinsics.camera_model, intrinsics.distortion_model, file);
  camera.width = intrinsics.width;
  camera.height = intrinsics.height;
  camera.params.assign(intrinsics.intrinsics.begin(), intrinsics.intrinsics.end());
  camera.params.insert(camera.params.end(), intrinsics.distortion_coeffs.begin(),
                       intrinsics.distortion_coeffs.end());
  camera.Check(file);
  return camera;
}

CameraIntrinsics FromCamera(const Camera& camera) {
  CameraIntrinsics out;
  out.camera_model = "pinhole";
  out.distortion_model = KalibrDistortionModelName(camera.model_id);
  for (int i = 0; i < 4; ++i) out.intrinsics[i] = camera.params.at(i);
  out.distortion_coeffs = camera.DistortionCoeffs();
  out.width = camera.width;
  out.height = camera.height;
  return out;
}

}  // namespace rigcal
