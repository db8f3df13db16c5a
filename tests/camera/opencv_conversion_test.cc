// Camera <-> OpenCV camera matrix and distortion coefficients.
#include "rigcal/camera/opencv_conversion.h"

#include <gtest/gtest.h>

#include "camera/test_cameras.h"

namespace rigcal {
namespace {

TEST(OpenCvConversion, RoundTripsBothModels) {
  for (const Camera& camera : {testing::EurocRadtanCamera(), testing::TumViEquidistantCamera()}) {
    const OpenCvIntrinsics cv_intrinsics = ToOpenCv(camera);
    EXPECT_EQ(cv_intrinsics.camera_matrix(0, 0), camera.fx());
    EXPECT_EQ(cv_intrinsics.camera_matrix(1, 1), camera.fy());
    EXPECT_EQ(cv_intrinsics.camera_matrix(0, 2), camera.cx());
    EXPECT_EQ(cv_intrinsics.camera_matrix(1, 2), camera.cy());
    EXPECT_EQ(cv_intrinsics.camera_matrix(0, 1), 0.0);
    EXPECT_EQ(cv_intrinsics.camera_matrix(2, 2), 1.0);
    ASSERT_EQ(cv_intrinsics.dist_coeffs.total(), 4u);
    EXPECT_EQ(cv_intrinsics.dist_coeffs.type(), CV_64F);
    for (int i = 0; i < 4; ++i)
      EXPECT_EQ(cv_intrinsics.dist_coeffs.at<double>(i), camera.params[4 + i]);
    const Camera back = FromOpenCv(camera.model_id, camera.width, camera.height,
                                   cv_intrinsics.camera_matrix, cv_intrinsics.dist_coeffs);
    EXPECT_EQ(back.model_id, camera.model_id);
    EXPECT_EQ(back.width, camera.width);
    EXPECT_EQ(back.height, camera.height);
    EXPECT_EQ(back.params, camera.params);
  }
}

TEST(OpenCvConversion, AcceptsLongerRadtanVectorsWithZeroExtras) {
  const Camera camera = testing::EurocRadtanCamera();
  const OpenCvIntrinsics cv_intrinsics = ToOpenCv(camera);
  for (int n : {5, 8, 12, 14}) {
    cv::Mat coeffs = cv::Mat::zeros(n, 1, CV_64F);  // column vector
    for (int i = 0; i < 4; ++i) coeffs.at<double>(i) = camera.params[4 + i];
    EXPECT_EQ(FromOpenCv(camera.model_id, 752, 480, cv_intrinsics.camera_matrix, coeffs).params,
              camera.params);
  }
  cv::Mat float_coeffs;
  cv_intrinsics.dist_coeffs.convertTo(float_coeffs, CV_32F);
  const Camera from_float =
      FromOpenCv(camera.model_id, 752, 480, cv_intrinsics.camera_matrix, float_coeffs);
  EXPECT_FLOAT_EQ(static_cast<float>(from_float.params[4]), static_cast<float>(camera.params[4]));
}

void ExpectFromOpenCvFails(CameraModelId model_id, const cv::Matx33d& k, const cv::Mat& coeffs,
                           const std::string& field, const std::string& substring) {
  try {
    FromOpenCv(model_id, 640, 480, k, coeffs, "calib.yml");
    ADD_FAILURE() << "accepted bad " << field;
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), "calib.yml");
    EXPECT_EQ(error.field(), field) << error.what();
    EXPECT_NE(std::string(error.what()).find(substring), std::string::npos) << error.what();
  }
}

TEST(OpenCvConversion, RejectsWhatTheModelsCannotRepresent) {
  const cv::Matx33d k(500, 0, 320, 0, 500, 240, 0, 0, 1);
  const cv::Mat four = (cv::Mat_<double>(1, 4) << 0.1, 0.01, 0.001, 0.0001);
  const cv::Mat with_k3 = (cv::Mat_<double>(1, 5) << 0.1, 0.01, 0.001, 0.0001, 0.02);
  ExpectFromOpenCvFails(CameraModelId::kPinholeRadtan, k, with_k3, "dist_coeffs",
                        "coefficient 4 (0-based, OpenCV order) must be 0");
  ExpectFromOpenCvFails(CameraModelId::kPinholeEquidistant, k, with_k3, "dist_coeffs",
                        "pinhole-equi expects 4 coefficients (k1, k2, k3, k4), got 5");
  ExpectFromOpenCvFails(CameraModelId::kPinholeRadtan, k, cv::Mat::zeros(1, 6, CV_64F),
                        "dist_coeffs", "got 6");
  ExpectFromOpenCvFails(CameraModelId::kPinholeRadtan, k, cv::Mat::zeros(2, 2, CV_64F),
                        "dist_coeffs", "1xN or Nx1");
  ExpectFromOpenCvFails(CameraModelId::kPinholeRadtan, k, cv::Mat(), "dist_coeffs", "1xN or Nx1");
  const cv::Matx33d skewed(500, 0.5, 320, 0, 500, 240, 0, 0, 1);
  ExpectFromOpenCvFails(CameraModelId::kPinholeRadtan, skewed, four, "camera_matrix", "no skew");
  const cv::Matx33d negative(-500, 0, 320, 0, 500, 240, 0, 0, 1);
  ExpectFromOpenCvFails(CameraModelId::kPinholeRadtan, negative, four, "fx", "positive");
}

}  // namespace
}  // namespace rigcal
