// The models beyond pinhole-radtan and pinhole-equi: OpenCV's 5- and
// 8-coefficient pinhole models against cv::projectPoints, Mei's omni model
// against cv::omnidir::projectPoints, and for every model the pixel -> ray ->
// pixel and ray -> pixel -> ray round trips over the field of view the image
// covers, Jacobians against central differences, and the edge of each
// model's valid cone.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>
#include <vector>

#include "camera/test_cameras.h"
#include "rigcal/camera/camera.h"
#include "rigcal/camera/opencv_conversion.h"
#include "rigcal/util/random.h"

namespace rigcal {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<Camera> NewCameras() {
  return {testing::Radtan5Camera(),           testing::RationalCamera(),
          testing::OmniRadtanCamera(),        testing::OmniCamera(),
          testing::DoubleSphereFisheyeCamera(), testing::EucmFisheyeCamera()};
}

// Every pixel corner of the image at a spacing of `step` px (borders included).
std::vector<Eigen::Vector2d> ImageGrid(const Camera& camera, double step) {
  std::vector<Eigen::Vector2d> pixels;
  for (double v = -0.5; v <= camera.height - 0.5; v += step) {
    for (double u = -0.5; u <= camera.width - 0.5; u += step) pixels.emplace_back(u, v);
  }
  return pixels;
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// 3D points at several depths along the rays of a 2-px grid over the image.
std::vector<cv::Point3d> ImagePoints(const Camera& camera) {
  std::vector<cv::Point3d> points;
  for (const Eigen::Vector2d& pixel : ImageGrid(camera, 2.0)) {
    Eigen::Vector3d ray;
    EXPECT_TRUE(camera.Unproject(pixel, &ray)) << pixel.transpose();
    for (double depth : {0.05, 1.0, 20.0, 500.0}) {
      const Eigen::Vector3d p = ray * (depth / ray.z());
      points.emplace_back(p.x(), p.y(), p.z());
    }
  }
  return points;
}

double MaxDifference(const Camera& camera, const std::vector<cv::Point3d>& points,
                     const std::vector<cv::Point2d>& reference) {
  double max_error = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector2d pixel;
    EXPECT_TRUE(camera.Project(Eigen::Vector3d(points[i].x, points[i].y, points[i].z), &pixel));
    max_error = std::max(max_error, (pixel - Eigen::Vector2d(reference[i].x, reference[i].y)).norm());
  }
  return max_error;
}

TEST(WideModels, OpenCvPinholeModelsMatchProjectPoints) {
  for (const Camera& camera : {testing::Radtan5Camera(), testing::RationalCamera()}) {
    const std::vector<cv::Point3d> points = ImagePoints(camera);
    const OpenCvIntrinsics cv_intrinsics = ToOpenCv(camera);
    ASSERT_EQ(cv_intrinsics.dist_coeffs.cols, static_cast<int>(camera.params.size()) - 4);
    std::vector<cv::Point2d> reference;
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv_intrinsics.camera_matrix,
                      cv_intrinsics.dist_coeffs, reference);
    const double max_error = MaxDifference(camera, points, reference);
    std::printf("[ measured ] %s vs cv::projectPoints: %zu points, max |diff| = %.3g px\n",
                CameraModelName(camera.model_id).c_str(), points.size(), max_error);
    EXPECT_LE(max_error, 1e-9);
    const Camera back = FromOpenCv(camera.model_id, camera.width, camera.height,
                                   cv_intrinsics.camera_matrix, cv_intrinsics.dist_coeffs);
    EXPECT_EQ(back.params, camera.params);
  }
}

TEST(WideModels, OmniRadtanMatchesOpenCvOmnidir) {
  // cv::omnidir is Mei's model with K (here skew-free), D = (k1, k2, p1, p2) and xi.
  for (const Camera& camera : {testing::OmniRadtanCamera(), testing::OmniCamera()}) {
    const std::vector<cv::Point3d> points = ImagePoints(camera);
    const cv::Matx33d k(camera.fx(), 0.0, camera.cx(), 0.0, camera.fy(), camera.cy(), 0, 0, 1);
    cv::Vec4d d(0, 0, 0, 0);
    if (camera.model_id == CameraModelId::kOmniRadtan) {
      d = cv::Vec4d(camera.params[5], camera.params[6], camera.params[7], camera.params[8]);
    }
    std::vector<cv::Point2d> reference;
    cv::omnidir::projectPoints(points, reference, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k,
                               camera.params[4], d);
    const double max_error = MaxDifference(camera, points, reference);
    std::printf("[ measured ] %s vs cv::omnidir::projectPoints: %zu points, max |diff| = %.3g px\n",
                CameraModelName(camera.model_id).c_str(), points.size(), max_error);
    EXPECT_LE(max_error, 1e-9);
  }
}

// The grid step of the whole-image round trips: every pixel corner, or every other one
// under AddressSanitizer (which makes these loops over millions of pixels 20x slower).
#if defined(__SANITIZE_ADDRESS__)
constexpr double kGridStep = 2.0;
#else
constexpr double kGridStep = 1.0;
#endif

// The largest angle off axis (radians) among the rays of an 8-px grid over the image.
double FieldOfViewHalfAngle(const Camera& camera) {
  double max_theta = 0.0;
  for (const Eigen::Vector2d& pixel : ImageGrid(camera, 8.0)) {
    Eigen::Vector3d ray;
    if (camera.Unproject(pixel, &ray)) max_theta = std::max(max_theta, std::acos(std::min(1.0, ray.z())));
  }
  return max_theta;
}

// pixel -> ray -> pixel over every pixel the model unprojects (grid of kGridStep px);
// returns the largest angle off axis among them (radians).
double ExpectPixelRoundTrip(const Camera& camera) {
  double max_error = 0.0, max_theta = 0.0;
  int count = 0, total = 0;
  for (const Eigen::Vector2d& pixel : ImageGrid(camera, kGridStep)) {
    ++total;
    Eigen::Vector3d ray;
    if (!camera.Unproject(pixel, &ray)) continue;
    EXPECT_NEAR(ray.norm(), 1.0, 1e-14);
    Eigen::Vector2d reprojected;
    if (!camera.Project(ray, &reprojected)) {
      ADD_FAILURE() << CameraModelName(camera.model_id) << ": " << pixel.transpose()
                    << " unprojects to a ray that does not project";
      continue;
    }
    max_error = std::max(max_error, (reprojected - pixel).norm());
    max_theta = std::max(max_theta, std::acos(std::min(1.0, ray.z())));
    Eigen::Vector2d normalized;
    if (ray.z() > 1e-6 && camera.UnprojectToNormalized(pixel, &normalized)) {
      EXPECT_LE((ray.head<2>() / ray.z() - normalized).norm(), 1e-12 * (1.0 + normalized.norm()));
    }
    ++count;
  }
  std::printf(
      "[ measured ] %s pixel->ray->pixel: %d of %d pixels unproject, max error = %.3g px, "
      "field of view %.1f deg\n",
      CameraModelName(camera.model_id).c_str(), count, total, max_error, 2 * max_theta * 180 / kPi);
  EXPECT_GT(count, total / 2);
  EXPECT_LE(max_error, 1e-9);
  return max_theta;
}

TEST(WideModels, PixelRayPixelRoundTrip) {
  for (const Camera& camera : NewCameras()) {
    const double max_theta = ExpectPixelRoundTrip(camera);
    if (camera.model_id == CameraModelId::kDoubleSphere ||
        camera.model_id == CameraModelId::kExtendedUnified) {
      // 200 degrees across the image's width: the widest rays left and right of the
      // principal point on its row.
      double left = 0.0, right = 0.0;
      for (double u = -0.5; u <= camera.width - 0.5; u += 0.5) {
        Eigen::Vector3d ray;
        if (!camera.Unproject(Eigen::Vector2d(u, camera.cy()), &ray)) continue;
        const double angle = AngleBetween(ray, Eigen::Vector3d::UnitZ());
        (u < camera.cx() ? left : right) = std::max(u < camera.cx() ? left : right, angle);
      }
      const double across = left + right;
      std::printf("[ measured ] %s: %.1f deg across the image's width\n",
                  CameraModelName(camera.model_id).c_str(), across * 180 / kPi);
      EXPECT_GE(across, 200.0 * kPi / 180.0) << CameraModelName(camera.model_id);
      EXPECT_GT(max_theta, 0.0);
    }
  }
}

// ray -> pixel -> ray for random rays (up to max_theta off axis) that land in the image.
void ExpectRayRoundTrip(const Camera& camera, double max_theta, uint64_t seed) {
  Random rng(seed);
  double max_angle = 0.0;
  int count = 0;
  for (int i = 0; i < 200000; ++i) {
    const double theta = std::acos(rng.Uniform(std::cos(max_theta), 1.0));
    const double phi = rng.Uniform(0.0, 2.0 * kPi);
    const Eigen::Vector3d ray(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
    Eigen::Vector2d pixel;
    if (!camera.Project(ray, &pixel) || !camera.IsInImage(pixel)) continue;
    Eigen::Vector3d back;
    ASSERT_TRUE(camera.Unproject(pixel, &back)) << pixel.transpose();
    max_angle = std::max(max_angle, AngleBetween(ray, back));
    ++count;
  }
  std::printf("[ measured ] %s ray->pixel->ray: %d rays in image, max angle = %.3g rad\n",
              CameraModelName(camera.model_id).c_str(), count, max_angle);
  EXPECT_GT(count, 20000);
  EXPECT_LE(max_angle, 1e-9);
}

// Rays up to 5% beyond the field of view the image covers (the radial
// polynomials of the pinhole models fold back into the image further out).
TEST(WideModels, RayPixelRayRoundTrip) {
  uint64_t seed = 31;
  for (const Camera& camera : NewCameras()) {
    ExpectRayRoundTrip(camera, std::min(1.05 * FieldOfViewHalfAngle(camera), kPi), seed++);
  }
}

// Projection Jacobians against central differences at rays across the image.
TEST(WideModels, JacobiansMatchFiniteDifferences) {
  Random rng(41);
  for (const Camera& camera : NewCameras()) {
    double max_rel_point = 0.0, max_rel_params = 0.0;
    int count = 0;
    std::vector<Eigen::Vector3d> points = {{0.0, 0.0, 1.0}, {1e-8, -2e-8, 1.0}};
    while (points.size() < 1500) {
      const Eigen::Vector2d pixel(rng.Uniform(-0.5, camera.width - 0.5),
                                  rng.Uniform(-0.5, camera.height - 0.5));
      Eigen::Vector3d ray;
      if (!camera.Unproject(pixel, &ray)) continue;
      // Stay off the edge of the valid cone, where a difference step may leave it.
      if (!CameraModelIsPinhole(camera.model_id) && ray.z() < -0.3) continue;
      points.push_back(ray * rng.Uniform(0.05, 50.0));
    }
    for (const Eigen::Vector3d& point : points) {
      Eigen::Vector2d pixel;
      Eigen::Matrix<double, 2, 3> d_point;
      Eigen::Matrix<double, 2, Eigen::Dynamic> d_params;
      ASSERT_TRUE(camera.Project(point, &pixel, &d_point, &d_params));
      Eigen::Matrix<double, 2, 3> numeric_point;
      Eigen::Matrix<double, 2, Eigen::Dynamic> numeric_params(2, camera.params.size());
      const double h = 1e-6 * point.norm();
      for (int i = 0; i < 3; ++i) {
        Eigen::Vector3d plus = point, minus = point;
        plus[i] += h;
        minus[i] -= h;
        numeric_point.col(i) = (camera.Project(plus) - camera.Project(minus)) / (2 * h);
      }
      for (size_t i = 0; i < camera.params.size(); ++i) {
        Camera plus = camera, minus = camera;
        const double step = 1e-6 * std::max(1.0, std::abs(camera.params[i]));
        plus.params[i] += step;
        minus.params[i] -= step;
        numeric_params.col(i) = (plus.Project(point) - minus.Project(point)) / (2 * step);
      }
      const double rel_point =
          (d_point - numeric_point).cwiseAbs().maxCoeff() / d_point.cwiseAbs().maxCoeff();
      const double rel_params =
          (d_params - numeric_params).cwiseAbs().maxCoeff() / d_params.cwiseAbs().maxCoeff();
      EXPECT_LE(rel_point, 1e-6) << CameraModelName(camera.model_id) << " " << point.transpose();
      EXPECT_LE(rel_params, 1e-6) << CameraModelName(camera.model_id) << " " << point.transpose();
      max_rel_point = std::max(max_rel_point, rel_point);
      max_rel_params = std::max(max_rel_params, rel_params);
      ++count;
    }
    std::printf(
        "[ measured ] %s Jacobians vs central differences, %d points: max rel error d/dpoint "
        "%.3g, d/dparams %.3g\n",
        CameraModelName(camera.model_id).c_str(), count, max_rel_point, max_rel_params);
  }
}

TEST(WideModels, ProjectRefusesRaysOutsideTheValidCone) {
  for (const Camera& camera : NewCameras()) {
    Eigen::Vector2d pixel(7.0, 8.0);
    EXPECT_FALSE(camera.Project(Eigen::Vector3d(0.0, 0.0, -1.0), &pixel))
        << CameraModelName(camera.model_id);
    EXPECT_FALSE(camera.Project(Eigen::Vector3d(0.1, 0.2, std::nan("")), &pixel));
    EXPECT_EQ(pixel, Eigen::Vector2d(7.0, 8.0));  // untouched
  }
  // The fisheye models see past 90 degrees: a point beside the camera projects.
  for (const Camera& camera :
       {testing::DoubleSphereFisheyeCamera(), testing::EucmFisheyeCamera()}) {
    Eigen::Vector2d pixel;
    EXPECT_TRUE(camera.Project(Eigen::Vector3d(1.0, 0.0, -0.05), &pixel));
    EXPECT_TRUE(camera.IsInImage(pixel)) << pixel.transpose();
  }
}

TEST(WideModels, CheckEnforcesParameterRanges) {
  Camera ds = testing::DoubleSphereFisheyeCamera();
  ds.params[5] = 1.2;  // alpha
  EXPECT_THROW(ds.Check(), InputError);
  Camera eucm = testing::EucmFisheyeCamera();
  eucm.params[5] = -0.1;  // beta
  EXPECT_THROW(eucm.Check(), InputError);
  Camera omni = testing::OmniCamera();
  omni.params[4] = -0.5;  // xi
  try {
    omni.Check("cams.yaml");
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "xi");
    EXPECT_NE(std::string(e.what()).find("omni-none accepts xi in [0"), std::string::npos)
        << e.what();
  }
  for (const Camera& camera : NewCameras()) EXPECT_NO_THROW(camera.Check());
}

TEST(WideModels, CliAndKalibrNames) {
  for (CameraModelId id : AllCameraModels()) {
    EXPECT_EQ(ParseCameraModelName(CameraModelName(id)), id);
    const CameraModelId kalibr =
        ParseKalibrCameraModel(KalibrCameraModelName(id), KalibrDistortionModelName(id));
    // Kalibr names the OpenCV pinhole models radtan (with the extension key).
    if (id == CameraModelId::kPinholeRadtan5 || id == CameraModelId::kPinholeRational) {
      EXPECT_EQ(kalibr, CameraModelId::kPinholeRadtan);
    } else {
      EXPECT_EQ(kalibr, id) << CameraModelName(id);
    }
  }
  EXPECT_EQ(ParseKalibrCameraModel("pinhole", "none"), CameraModelId::kPinholeRadtan);
  EXPECT_THROW(ParseKalibrCameraModel("pinhole", "fov"), InputError);
  EXPECT_THROW(ParseKalibrCameraModel("ds", "radtan"), InputError);
  EXPECT_THROW(ParseKalibrCameraModel("scaramuzza", "none"), InputError);
}

}  // namespace
}  // namespace rigcal
