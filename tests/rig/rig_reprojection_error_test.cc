// RigReprojectionError (autodiff functor) and RigReprojectionCost (the transforms'
// derivatives written out, what the rig adjustment uses): residuals against the chained
// transforms through Camera::Project, and Jacobians checked against central differences (in
// the transforms' Se3LeftManifold tangent spaces) and against each other, for 1, 2 and 3
// transforms and both camera models.
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "rigcal/camera/camera.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/geometry/se3_manifold.h"
#include "rigcal/rig/cost_functions/rig_reprojection_cost.h"
#include "rigcal/rig/cost_functions/rig_reprojection_error.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

Camera TestCamera(int model) {
  if (model == 0) {
    return {CameraModelId::kPinholeRadtan, 752, 480,
            {458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359, 1.76e-05}};
  }
  return {CameraModelId::kPinholeEquidistant, 752, 480,
          {330.0, 329.5, 376.2, 240.7, -0.01, 0.003, -0.0005, 0.00003}};
}

template <int N>
ceres::CostFunction* Create(const Camera& camera, const Eigen::Vector2d& pixel,
                            const Eigen::Vector3d& point, double sigma, bool analytic = false) {
  return VisitCameraModel(camera.model_id, [&](auto model) -> ceres::CostFunction* {
    if (analytic) return RigReprojectionCost<decltype(model), N>::Create(pixel, point, sigma);
    return RigReprojectionError<decltype(model), N>::Create(pixel, point, sigma);
  });
}

class RigReprojectionErrorTest : public ::testing::TestWithParam<std::tuple<int, int, bool>> {};

TEST_P(RigReprojectionErrorTest, ResidualAndGradientCheck) {
  const auto [model, num_transforms, analytic_cost] = GetParam();
  const Camera camera = TestCamera(model);
  Random rng(7 + 10 * model + num_transforms);
  Se3LeftManifold manifold;
  for (int trial = 0; trial < 10; ++trial) {
    // A chain whose product puts the point about 1 m in front of the camera.
    std::vector<Rigid3> chain;
    for (int i = 0; i + 1 < num_transforms; ++i) chain.push_back(testing::RandomRigid3(rng, 0.3, 0.1));
    Rigid3 rest = Rigid3::Identity();
    for (const Rigid3& T : chain) rest = rest * T;
    const Rigid3 T_cam_board(ExpSO3(testing::RandomRotationVector(rng, 0.5)),
                             Eigen::Vector3d(rng.Uniform(-0.2, 0.2), rng.Uniform(-0.2, 0.2),
                                             rng.Uniform(0.7, 1.4)));
    chain.insert(chain.begin(), T_cam_board * rest.Inverse());  // T_1 * (T_2 ... T_n) = T_cam_board
    const Eigen::Vector3d point(rng.Uniform(-0.2, 0.2), rng.Uniform(-0.2, 0.2), 0.0);
    const Eigen::Vector2d pixel(rng.Uniform(100, 600), rng.Uniform(100, 400));
    const double sigma = 0.3;
    std::unique_ptr<ceres::CostFunction> cost(
        num_transforms == 1   ? Create<1>(camera, pixel, point, sigma, analytic_cost)
        : num_transforms == 2 ? Create<2>(camera, pixel, point, sigma, analytic_cost)
                              : Create<3>(camera, pixel, point, sigma, analytic_cost));
    // The other implementation, for the identity check below.
    std::unique_ptr<ceres::CostFunction> other(
        num_transforms == 1   ? Create<1>(camera, pixel, point, sigma, !analytic_cost)
        : num_transforms == 2 ? Create<2>(camera, pixel, point, sigma, !analytic_cost)
                              : Create<3>(camera, pixel, point, sigma, !analytic_cost));
    std::vector<double> intrinsics = camera.params;
    std::vector<std::array<double, 7>> blocks;
    for (const Rigid3& T : chain) blocks.push_back(PackRigid3(T));
    std::vector<const double*> params = {intrinsics.data()};
    for (const auto& b : blocks) params.push_back(b.data());

    double residuals[2];
    ASSERT_TRUE(cost->Evaluate(params.data(), residuals, nullptr));
    const Eigen::Vector2d expected = (camera.Project(T_cam_board * point) - pixel) / sigma;
    EXPECT_NEAR(residuals[0], expected.x(), 1e-9);
    EXPECT_NEAR(residuals[1], expected.y(), 1e-9);

    // Autodiff Jacobians (transform blocks through Se3LeftManifold::PlusJacobian) against
    // central differences of r(intrinsics + h e_j) and r(Plus(T, h e_j)) in the tangent space.
    std::vector<Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::RowMajor>> jac(params.size());
    std::vector<double*> jac_ptr;
    jac[0].resize(2, 8);
    jac_ptr.push_back(jac[0].data());
    for (size_t b = 1; b < params.size(); ++b) {
      jac[b].resize(2, 7);
      jac_ptr.push_back(jac[b].data());
    }
    ASSERT_TRUE(cost->Evaluate(params.data(), residuals, jac_ptr.data()));
    {
      std::vector<Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::RowMajor>> jac2 = jac;
      std::vector<double*> ptr2;
      for (auto& j : jac2) ptr2.push_back(j.data());
      double r2[2];
      ASSERT_TRUE(other->Evaluate(params.data(), r2, ptr2.data()));
      EXPECT_NEAR(r2[0], residuals[0], 1e-12);
      EXPECT_NEAR(r2[1], residuals[1], 1e-12);
      for (size_t b = 0; b < jac.size(); ++b) {
        EXPECT_LT((jac2[b] - jac[b]).norm(), 1e-12 * jac[b].norm()) << "block " << b;
      }
    }
    auto evaluate = [&](const std::vector<const double*>& p) {
      Eigen::Vector2d r;
      EXPECT_TRUE(cost->Evaluate(p.data(), r.data(), nullptr));
      return r;
    };
    for (size_t b = 0; b < params.size(); ++b) {
      const int dim = b == 0 ? 8 : 6;
      Eigen::MatrixXd analytic = jac[b];
      if (b > 0) {
        Eigen::Matrix<double, 7, 6, Eigen::RowMajor> plus_jacobian;
        manifold.PlusJacobian(params[b], plus_jacobian.data());
        analytic = jac[b] * plus_jacobian;
      }
      Eigen::MatrixXd numeric(2, dim);
      for (int j = 0; j < dim; ++j) {
        std::vector<double> plus(params[b], params[b] + (b == 0 ? 8 : 7));
        std::vector<double> minus = plus;
        const double h = b == 0 ? 1e-6 * std::max(1.0, std::abs(plus[j])) : 1e-6;
        if (b == 0) {
          plus[j] += h;
          minus[j] -= h;
        } else {
          double delta[6] = {0, 0, 0, 0, 0, 0};
          delta[j] = h;
          manifold.Plus(params[b], delta, plus.data());
          delta[j] = -h;
          manifold.Plus(params[b], delta, minus.data());
        }
        std::vector<const double*> p_plus = params, p_minus = params;
        p_plus[b] = plus.data();
        p_minus[b] = minus.data();
        numeric.col(j) = (evaluate(p_plus) - evaluate(p_minus)) / (2.0 * h);
      }
      EXPECT_LT((analytic - numeric).norm(), 1e-6 * analytic.norm())
          << "block " << b << "\n" << analytic << "\n" << numeric;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(ModelsAndChains, RigReprojectionErrorTest,
                         ::testing::Combine(::testing::Values(0, 1), ::testing::Values(1, 2, 3),
                                            ::testing::Bool()));

TEST(RigReprojectionErrorTest, PointBehindCameraFails) {
  const Camera camera = TestCamera(0);
  std::unique_ptr<ceres::CostFunction> cost(
      Create<2>(camera, Eigen::Vector2d(300, 200), Eigen::Vector3d(0.1, 0.1, 0.0), 1.0));
  std::vector<double> intrinsics = camera.params;
  const auto a = PackRigid3(Rigid3::Identity());
  const auto b = PackRigid3(Rigid3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, -1)));
  const double* params[3] = {intrinsics.data(), a.data(), b.data()};
  double residuals[2];
  EXPECT_FALSE(cost->Evaluate(params, residuals, nullptr));
}

}  // namespace
}  // namespace rigcal
