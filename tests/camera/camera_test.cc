// rigcal::Camera: Jacobians against central finite differences, Check()
// errors and model-name parsing.
#include "rigcal/camera/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "camera/test_cameras.h"
#include "rigcal/util/random.h"

namespace rigcal {
namespace {

using Matrix23 = Eigen::Matrix<double, 2, 3>;
using Matrix2X = Eigen::Matrix<double, 2, Eigen::Dynamic>;

Eigen::Vector2d ProjectOrDie(const Camera& camera, const Eigen::Vector3d& point) {
  Eigen::Vector2d pixel;
  EXPECT_TRUE(camera.Project(point, &pixel));
  return pixel;
}

// Central differences of the projection w.r.t. the point and the parameters.
void NumericJacobians(const Camera& camera, const Eigen::Vector3d& point, Matrix23* d_point,
                      Matrix2X* d_params) {
  const double h_point = 1e-6 * point.norm();
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d plus = point, minus = point;
    plus[i] += h_point;
    minus[i] -= h_point;
    d_point->col(i) =
        (ProjectOrDie(camera, plus) - ProjectOrDie(camera, minus)) / (plus[i] - minus[i]);
  }
  const int n = static_cast<int>(camera.params.size());
  d_params->resize(2, n);
  for (int i = 0; i < n; ++i) {
    Camera plus = camera, minus = camera;
    const double h = 1e-6 * std::max(1.0, std::abs(camera.params[i]));
    plus.params[i] += h;
    minus.params[i] -= h;
    d_params->col(i) = (ProjectOrDie(plus, point) - ProjectOrDie(minus, point)) /
                       (plus.params[i] - minus.params[i]);
  }
}

// Expects the relative error (max-norm of the difference over the max-norm
// of the analytic Jacobian) <= 1e-6 at points across the image and on axis.
void ExpectJacobiansMatchFiniteDifferences(const Camera& camera, uint64_t seed) {
  Random rng(seed);
  double max_rel_point = 0.0, max_rel_params = 0.0;
  std::vector<Eigen::Vector3d> points = {{0.0, 0.0, 1.0}, {1e-8, -2e-8, 1.0}, {0.0, 3e-7, 2.0}};
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d pixel(rng.Uniform(-0.5, camera.width - 0.5),
                                rng.Uniform(-0.5, camera.height - 0.5));
    Eigen::Vector3d ray;
    ASSERT_TRUE(camera.Unproject(pixel, &ray));
    points.push_back(ray * rng.Uniform(0.05, 50.0));
  }
  for (const Eigen::Vector3d& point : points) {
    Eigen::Vector2d pixel, pixel_plain;
    Matrix23 d_point;
    Matrix2X d_params;
    ASSERT_TRUE(camera.Project(point, &pixel, &d_point, &d_params));
    ASSERT_TRUE(camera.Project(point, &pixel_plain));
    EXPECT_LE((pixel - pixel_plain).norm(), 1e-12);  // Jet and double paths, last bits
    ASSERT_EQ(d_params.cols(), static_cast<int>(camera.params.size()));
    Matrix23 numeric_point;
    Matrix2X numeric_params;
    NumericJacobians(camera, point, &numeric_point, &numeric_params);
    const double rel_point =
        (d_point - numeric_point).cwiseAbs().maxCoeff() / d_point.cwiseAbs().maxCoeff();
    const double rel_params =
        (d_params - numeric_params).cwiseAbs().maxCoeff() / d_params.cwiseAbs().maxCoeff();
    EXPECT_LE(rel_point, 1e-6) << point.transpose() << "\n" << d_point << "\n" << numeric_point;
    EXPECT_LE(rel_params, 1e-6) << point.transpose() << "\n" << d_params << "\n" << numeric_params;
    max_rel_point = std::max(max_rel_point, rel_point);
    max_rel_params = std::max(max_rel_params, rel_params);
  }
  std::printf(
      "[ measured ] %s Jacobians vs central differences, %zu points: max rel error "
      "d/dpoint %.3g, d/dparams %.3g\n",
      CameraModelName(camera.model_id).c_str(), points.size(), max_rel_point, max_rel_params);
}

TEST(Camera, RadtanJacobiansMatchFiniteDifferences) {
  ExpectJacobiansMatchFiniteDifferences(testing::EurocRadtanCamera(), 21);
}

TEST(Camera, EquidistantJacobiansMatchFiniteDifferences) {
  ExpectJacobiansMatchFiniteDifferences(testing::WideEquidistantCamera(), 22);
}

TEST(Camera, JacobianOnOpticalAxisIsPinhole) {
  // At the principal point both models reduce to u = fx x / z + cx.
  for (const Camera& camera : {testing::EurocRadtanCamera(), testing::WideEquidistantCamera()}) {
    Eigen::Vector2d pixel;
    Matrix23 d_point;
    ASSERT_TRUE(camera.Project(Eigen::Vector3d(0, 0, 2), &pixel, &d_point));
    Matrix23 expected;
    expected << camera.fx() / 2, 0, 0, 0, camera.fy() / 2, 0;
    EXPECT_LE((d_point - expected).cwiseAbs().maxCoeff(), 1e-12) << d_point;
  }
}

TEST(Camera, OnlyParamJacobianRequested) {
  const Camera camera = testing::EurocRadtanCamera();
  Eigen::Vector2d pixel;
  Matrix2X d_params;
  ASSERT_TRUE(camera.Project(Eigen::Vector3d(0.3, -0.2, 1.5), &pixel, nullptr, &d_params));
  // d u / d cx = 1, d v / d cy = 1, d u / d fy = 0.
  EXPECT_EQ(d_params(0, 2), 1.0);
  EXPECT_EQ(d_params(1, 3), 1.0);
  EXPECT_EQ(d_params(0, 1), 0.0);
}

// Expects Check() to throw InputError for `field` with `substring` in what().
void ExpectCheckFails(const Camera& camera, const std::string& field,
                      const std::string& substring) {
  try {
    camera.Check("camchain.yaml");
    ADD_FAILURE() << "Check() accepted a camera with a bad " << field;
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), "camchain.yaml");
    EXPECT_EQ(error.field(), field) << error.what();
    EXPECT_NE(std::string(error.what()).find(substring), std::string::npos) << error.what();
  }
}

TEST(Camera, CheckAcceptsValidCameras) {
  EXPECT_NO_THROW(testing::EurocRadtanCamera().Check());
  EXPECT_NO_THROW(testing::TumViEquidistantCamera().Check());
}

TEST(Camera, CheckRejectsBadCameras) {
  const Camera good = testing::EurocRadtanCamera();
  Camera c = good;
  c.width = 0;
  ExpectCheckFails(c, "resolution", "image size must be positive, got [0, 480]");
  c = good;
  c.height = -3;
  ExpectCheckFails(c, "resolution", "got [752, -3]");
  c = good;
  c.params.resize(4);
  ExpectCheckFails(c, "params",
                   "pinhole-radtan expects 8 parameters [fx, fy, cx, cy, k1, k2, p1, p2], got 4");
  c = good;
  c.params[0] = -458.0;
  ExpectCheckFails(c, "fx", "focal length must be positive (pixels), got -458");
  c = good;
  c.params[1] = 0.0;
  ExpectCheckFails(c, "fy", "focal length must be positive");
  c = good;
  c.params[1] = std::numeric_limits<double>::quiet_NaN();
  ExpectCheckFails(c, "fy", "must be a finite number, got nan");
  c = good;
  c.params[3] = std::numeric_limits<double>::infinity();
  ExpectCheckFails(c, "cy", "must be a finite number, got inf");
  c = good;
  c.params[7] = std::numeric_limits<double>::infinity();
  ExpectCheckFails(c, "p2", "finite");
  c = testing::WideEquidistantCamera();
  c.params[6] = std::nan("");
  ExpectCheckFails(c, "k3", "finite");
  c.params.push_back(0.0);
  ExpectCheckFails(c, "params",
                   "pinhole-equi expects 8 parameters [fx, fy, cx, cy, k1, k2, k3, "
                   "k4], got 9");
  // The message names file and field.
  c = good;
  c.params[0] = -1.0;
  try {
    c.Check("cams/camchain.yaml");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "cams/camchain.yaml: 'fx': focal length must be positive (pixels), got -1");
  }
}

TEST(CameraModelName, ParsesCliNames) {
  EXPECT_EQ(ParseCameraModelName("pinhole-radtan"), CameraModelId::kPinholeRadtan);
  EXPECT_EQ(ParseCameraModelName("pinhole-equi"), CameraModelId::kPinholeEquidistant);
  EXPECT_EQ(ParseCameraModelName("pinhole-equidistant"), CameraModelId::kPinholeEquidistant);
  for (CameraModelId id : {CameraModelId::kPinholeRadtan, CameraModelId::kPinholeEquidistant}) {
    EXPECT_EQ(ParseCameraModelName(CameraModelName(id)), id);
    EXPECT_EQ(ParseKalibrCameraModel("pinhole", KalibrDistortionModelName(id)), id);
  }
  EXPECT_EQ(CameraModelName(CameraModelId::kPinholeEquidistant), "pinhole-equi");
  EXPECT_EQ(KalibrDistortionModelName(CameraModelId::kPinholeRadtan), "radtan");
  EXPECT_EQ(CameraModelNumParams(CameraModelId::kPinholeEquidistant), 8);
  EXPECT_EQ(CameraModelParamsInfo(CameraModelId::kPinholeEquidistant),
            "fx, fy, cx, cy, k1, k2, k3, k4");
}

TEST(CameraModelName, RejectsUnknownCliNames) {
  for (const std::string name : {"pinhole-fov", "Pinhole-Radtan", "radtan", "", "pinhole-equi "}) {
    try {
      ParseCameraModelName(name, "", "--models");
      ADD_FAILURE() << "accepted '" << name << "'";
    } catch (const InputError& error) {
      EXPECT_EQ(std::string(error.what()),
                "'--models': unknown camera model '" + name +
                    "'; accepted: pinhole-radtan, pinhole-radtan5, pinhole-rational, "
                    "pinhole-equi, omni-radtan, omni-none, ds-none, eucm-none "
                    "(pinhole-equidistant is pinhole-equi)");
    }
  }
}

TEST(CameraModelName, RejectsUnknownKalibrModels) {
  try {
    ParseKalibrCameraModel("scaramuzza", "none", "camchain.yaml");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(error.field(), "camera_model");
    EXPECT_EQ(std::string(error.what()),
              "camchain.yaml: 'camera_model': unsupported camera_model 'scaramuzza'; accepted: "
              "pinhole, omni, ds, eucm (pinhole with radtan, equidistant or none; omni with "
              "radtan or none; ds with none; eucm with none)");
  }
  for (const std::string distortion : {"fov", "equi", "Radtan"}) {
    try {
      ParseKalibrCameraModel("pinhole", distortion, "camchain.yaml");
      ADD_FAILURE() << "accepted '" << distortion << "'";
    } catch (const InputError& error) {
      EXPECT_EQ(error.field(), "distortion_model");
      EXPECT_NE(std::string(error.what()).find("accepted: pinhole with radtan, equidistant or none"),
                std::string::npos);
    }
  }
}

TEST(CameraModelName, VisitRejectsInvalidId) {
  EXPECT_THROW(CameraModelNumParams(static_cast<CameraModelId>(99)), CheckError);
}

TEST(Camera, IsInImageUsesOpenCvPixelConvention) {
  const Camera camera = testing::EurocRadtanCamera();
  EXPECT_TRUE(camera.IsInImage(Eigen::Vector2d(-0.5, -0.5)));
  EXPECT_TRUE(camera.IsInImage(Eigen::Vector2d(751.49, 479.49)));
  EXPECT_FALSE(camera.IsInImage(Eigen::Vector2d(751.5, 10)));
  EXPECT_FALSE(camera.IsInImage(Eigen::Vector2d(10, -0.51)));
}

}  // namespace
}  // namespace rigcal
