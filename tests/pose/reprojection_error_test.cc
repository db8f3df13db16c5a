// BoardReprojectionError: residual values against Camera::Project, and its
// autodiff Jacobians against central differences (the pose block in the
// tangent space of Se3LeftManifold), for both camera models.
#include <memory>

#include <gtest/gtest.h>

#include "rigcal/camera/camera.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/geometry/se3_manifold.h"
#include "rigcal/pose/reprojection_error.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

Camera RadtanCamera() {
  return {CameraModelId::kPinholeRadtan, 752, 480,
          {458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359, 1.76e-05}};
}
Camera EquiCamera() {
  return {CameraModelId::kPinholeEquidistant, 752, 480,
          {330.0, 329.5, 376.2, 240.7, -0.01, 0.003, -0.0005, 0.00003}};
}

class ReprojectionErrorTest : public ::testing::TestWithParam<int> {};

TEST_P(ReprojectionErrorTest, ResidualMatchesCameraAndGradientsMatchNumeric) {
  const Camera camera = GetParam() == 0 ? RadtanCamera() : EquiCamera();
  Random rng(51 + GetParam());
  for (int trial = 0; trial < 20; ++trial) {
    const Rigid3 T_cam_board(ExpSO3(testing::RandomRotationVector(rng, 0.6)),
                             Eigen::Vector3d(rng.Uniform(-0.2, 0.2), rng.Uniform(-0.2, 0.2),
                                             rng.Uniform(0.6, 1.5)));
    const Eigen::Vector3d point(rng.Uniform(-0.3, 0.3), rng.Uniform(-0.3, 0.3), 0.0);
    const Eigen::Vector2d pixel(rng.Uniform(100, 600), rng.Uniform(100, 400));
    const double sigma = 0.5;
    std::unique_ptr<ceres::CostFunction> cost(VisitCameraModel(camera.model_id, [&](auto model) {
      return BoardReprojectionError<decltype(model)>::Create(pixel, point, sigma);
    }));
    std::vector<double> intrinsics = camera.params;
    const auto pose = PackRigid3(T_cam_board);
    const double* params[2] = {intrinsics.data(), pose.data()};
    double residuals[2];
    ASSERT_TRUE(cost->Evaluate(params, residuals, nullptr));
    const Eigen::Vector2d expected = (camera.Project(T_cam_board * point) - pixel) / sigma;
    EXPECT_NEAR(residuals[0], expected.x(), 1e-9);
    EXPECT_NEAR(residuals[1], expected.y(), 1e-9);

    // Autodiff Jacobians (pose block through Se3LeftManifold::PlusJacobian)
    // against central differences of r(intrinsics + d) and r(Plus(pose, delta)).
    Eigen::Matrix<double, 2, 8, Eigen::RowMajor> j_intrinsics;
    Eigen::Matrix<double, 2, 7, Eigen::RowMajor> j_pose;
    double* jacobians[2] = {j_intrinsics.data(), j_pose.data()};
    ASSERT_TRUE(cost->Evaluate(params, residuals, jacobians));
    Se3LeftManifold manifold;
    Eigen::Matrix<double, 7, 6, Eigen::RowMajor> plus_jacobian;
    manifold.PlusJacobian(pose.data(), plus_jacobian.data());
    const Eigen::Matrix<double, 2, 6> j_tangent = j_pose * plus_jacobian;
    auto evaluate = [&](const std::vector<double>& k, const double* p) {
      const double* ps[2] = {k.data(), p};
      Eigen::Vector2d r;
      EXPECT_TRUE(cost->Evaluate(ps, r.data(), nullptr));
      return r;
    };
    for (int i = 0; i < 8; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(intrinsics[i]));
      std::vector<double> plus = intrinsics, minus = intrinsics;
      plus[i] += h;
      minus[i] -= h;
      const Eigen::Vector2d numeric =
          (evaluate(plus, pose.data()) - evaluate(minus, pose.data())) / (2.0 * h);
      EXPECT_LT((numeric - j_intrinsics.col(i)).norm(), 1e-6 * (1.0 + numeric.norm())) << i;
    }
    for (int i = 0; i < 6; ++i) {
      const double h = 1e-6;
      double delta[6] = {0, 0, 0, 0, 0, 0};
      std::array<double, 7> plus, minus;
      delta[i] = h;
      manifold.Plus(pose.data(), delta, plus.data());
      delta[i] = -h;
      manifold.Plus(pose.data(), delta, minus.data());
      const Eigen::Vector2d numeric =
          (evaluate(intrinsics, plus.data()) - evaluate(intrinsics, minus.data())) / (2.0 * h);
      EXPECT_LT((numeric - j_tangent.col(i)).norm(), 1e-6 * (1.0 + numeric.norm())) << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, ReprojectionErrorTest, ::testing::Values(0, 1));

TEST(ReprojectionError, PointBehindCameraFails) {
  const Camera camera = RadtanCamera();
  std::unique_ptr<ceres::CostFunction> cost(BoardReprojectionError<PinholeRadtanModel>::Create(
      Eigen::Vector2d(10, 10), Eigen::Vector3d(0, 0, 0)));
  std::vector<double> intrinsics = camera.params;
  const auto pose = PackRigid3(Rigid3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, -1)));
  const double* params[2] = {intrinsics.data(), pose.data()};
  double residuals[2];
  EXPECT_FALSE(cost->Evaluate(params, residuals, nullptr));
}

}  // namespace
}  // namespace rigcal
