// The camera-model templates against OpenCV, and unproject/project round trips,
// over every pixel of the image (pixel-corner grid, borders included).
#include "rigcal/camera/camera_models.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <vector>

#include "camera/test_cameras.h"
#include "rigcal/camera/camera.h"
#include "rigcal/camera/opencv_conversion.h"
#include "rigcal/util/random.h"

namespace rigcal {
namespace {

constexpr double kPi = 3.14159265358979323846;
const double kDepths[] = {0.05, 1.0, 20.0, 500.0};

// Every pixel corner and centre row/column spacing 1 px: u = -0.5, 0.5, ...,
// W - 0.5 (both image borders) and likewise v.
std::vector<Eigen::Vector2d> WholeImageGrid(const Camera& camera) {
  std::vector<Eigen::Vector2d> pixels;
  for (int j = 0; j <= camera.height; ++j) {
    for (int i = 0; i <= camera.width; ++i) pixels.emplace_back(i - 0.5, j - 0.5);
  }
  return pixels;
}

// 3D points at every depth along the rays of the whole-image grid.
std::vector<cv::Point3d> WholeImagePoints(const Camera& camera) {
  std::vector<cv::Point3d> points;
  for (const Eigen::Vector2d& pixel : WholeImageGrid(camera)) {
    Eigen::Vector3d ray;
    EXPECT_TRUE(camera.Unproject(pixel, &ray)) << pixel.transpose();
    for (double depth : kDepths) {
      const Eigen::Vector3d p = ray * (depth / ray.z());
      points.emplace_back(p.x(), p.y(), p.z());
    }
  }
  return points;
}

double MaxProjectionDifference(const Camera& camera, const std::vector<cv::Point3d>& points,
                               const std::vector<cv::Point2d>& opencv_pixels) {
  EXPECT_EQ(points.size(), opencv_pixels.size());
  double max_error = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector2d pixel;
    EXPECT_TRUE(camera.Project(Eigen::Vector3d(points[i].x, points[i].y, points[i].z), &pixel));
    max_error = std::max(max_error,
                         (pixel - Eigen::Vector2d(opencv_pixels[i].x, opencv_pixels[i].y)).norm());
  }
  return max_error;
}

TEST(CameraModels, RadtanMatchesOpenCvProjectPointsOverWholeImage) {
  const Camera camera = testing::EurocRadtanCamera();
  const std::vector<cv::Point3d> points = WholeImagePoints(camera);
  const OpenCvIntrinsics cv_intrinsics = ToOpenCv(camera);
  std::vector<cv::Point2d> opencv_pixels;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv_intrinsics.camera_matrix,
                    cv_intrinsics.dist_coeffs, opencv_pixels);
  const double max_error = MaxProjectionDifference(camera, points, opencv_pixels);
  std::printf("[ measured ] radtan vs cv::projectPoints: %zu points, max |diff| = %.3g px\n",
              points.size(), max_error);
  EXPECT_LE(max_error, 1e-9);
}

void ExpectEquidistantMatchesOpenCv(const Camera& camera, const std::vector<cv::Point3d>& points) {
  const OpenCvIntrinsics cv_intrinsics = ToOpenCv(camera);
  std::vector<cv::Point2d> opencv_pixels;
  cv::fisheye::projectPoints(points, opencv_pixels, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                             cv_intrinsics.camera_matrix, cv_intrinsics.dist_coeffs);
  const double max_error = MaxProjectionDifference(camera, points, opencv_pixels);
  std::printf(
      "[ measured ] equidistant vs cv::fisheye::projectPoints: %zu points, "
      "max |diff| = %.3g px\n",
      points.size(), max_error);
  EXPECT_LE(max_error, 1e-9);
}

TEST(CameraModels, EquidistantMatchesOpenCvFisheyeOverWholeImage) {
  const Camera camera = testing::WideEquidistantCamera();
  ExpectEquidistantMatchesOpenCv(camera, WholeImagePoints(camera));
}

TEST(CameraModels, EquidistantMatchesOpenCvFisheyeUpTo89Degrees) {
  // TUM VI: rays from the optical axis (exactly) up to 89 degrees off axis.
  const Camera camera = testing::TumViEquidistantCamera();
  std::vector<cv::Point3d> points = {{0.0, 0.0, 1.0}, {1e-9, -1e-9, 1.0}};
  for (double theta = 0.0; theta <= 89.0 * kPi / 180.0; theta += 0.01) {
    for (double phi = 0.0; phi < 2.0 * kPi; phi += 0.1) {
      for (double depth : kDepths) {
        points.emplace_back(std::sin(theta) * std::cos(phi) * depth / std::cos(theta),
                            std::sin(theta) * std::sin(phi) * depth / std::cos(theta), depth);
      }
    }
  }
  ExpectEquidistantMatchesOpenCv(camera, points);
}

// pixel -> ray -> pixel over the whole image.
void ExpectPixelRoundTrip(const Camera& camera) {
  double max_error = 0.0;
  int count = 0;
  for (const Eigen::Vector2d& pixel : WholeImageGrid(camera)) {
    Eigen::Vector3d ray;
    ASSERT_TRUE(camera.Unproject(pixel, &ray)) << pixel.transpose();
    EXPECT_NEAR(ray.norm(), 1.0, 1e-15);
    Eigen::Vector2d normalized;
    ASSERT_TRUE(camera.UnprojectToNormalized(pixel, &normalized));
    EXPECT_LE((ray.head<2>() / ray.z() - normalized).norm(), 1e-14 * (1.0 + normalized.norm()));
    Eigen::Vector2d reprojected;
    ASSERT_TRUE(camera.Project(ray, &reprojected));
    max_error = std::max(max_error, (reprojected - pixel).norm());
    ++count;
  }
  std::printf("[ measured ] %s pixel->ray->pixel: %d pixels, max error = %.3g px\n",
              CameraModelName(camera.model_id).c_str(), count, max_error);
  EXPECT_LE(max_error, 1e-9);
}

TEST(CameraModels, RadtanPixelRayPixelRoundTrip) {
  ExpectPixelRoundTrip(testing::EurocRadtanCamera());
}

TEST(CameraModels, EquidistantPixelRayPixelRoundTrip) {
  ExpectPixelRoundTrip(testing::WideEquidistantCamera());
}

// ray -> pixel -> ray for random rays that project into the image.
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
    ASSERT_TRUE(camera.Project(ray, &pixel));
    if (!camera.IsInImage(pixel)) continue;
    Eigen::Vector3d back;
    ASSERT_TRUE(camera.Unproject(pixel, &back)) << pixel.transpose();
    max_angle = std::max(max_angle, std::atan2(ray.cross(back).norm(), ray.dot(back)));
    ++count;
  }
  std::printf("[ measured ] %s ray->pixel->ray: %d rays in image, max angle = %.3g rad\n",
              CameraModelName(camera.model_id).c_str(), count, max_angle);
  EXPECT_GT(count, 50000);
  EXPECT_LE(max_angle, 1e-12);
}

TEST(CameraModels, RadtanRayPixelRayRoundTrip) {
  ExpectRayRoundTrip(testing::EurocRadtanCamera(), 60.0 * kPi / 180.0, 11);
}

TEST(CameraModels, EquidistantRayPixelRayRoundTrip) {
  ExpectRayRoundTrip(testing::WideEquidistantCamera(), 85.0 * kPi / 180.0, 12);
  ExpectRayRoundTrip(testing::TumViEquidistantCamera(), 89.9 * kPi / 180.0, 13);
}

TEST(CameraModels, EquidistantUnprojectFailsOutsideFrontHemisphere) {
  const Camera camera = testing::TumViEquidistantCamera();
  const double* params = camera.params.data();
  const double theta_d_max = PinholeEquidistantModel::DistortAngle(params, kPi / 2.0);
  int inside = 0, outside = 0;
  for (const Eigen::Vector2d& pixel : WholeImageGrid(camera)) {
    const double theta_d = std::hypot((pixel.x() - camera.cx()) / camera.fx(),
                                      (pixel.y() - camera.cy()) / camera.fy());
    Eigen::Vector3d ray;
    const bool ok = camera.Unproject(pixel, &ray);
    if (theta_d < theta_d_max - 1e-9) {
      EXPECT_TRUE(ok) << pixel.transpose();
      ++inside;
      Eigen::Vector2d reprojected;
      if (ok && ray.z() > 1e-6) {  // projection is ill-conditioned at 90 degrees
        ASSERT_TRUE(camera.Project(ray, &reprojected));
        EXPECT_LE((reprojected - pixel).norm(), 1e-9) << pixel.transpose();
      }
    } else if (theta_d > theta_d_max + 1e-9) {
      EXPECT_FALSE(ok) << pixel.transpose();
      ++outside;
    }
  }
  EXPECT_GT(inside, 100000);
  EXPECT_GT(outside, 10000);  // the four corners of the TUM VI image
}

TEST(CameraModels, RadtanUndistortFailsBeyondFold) {
  // a_d = a (1 - 0.5 r^2) peaks at r = sqrt(2/3), r_d = 0.5443: larger
  // distorted radii have no preimage.
  const double params[8] = {500, 500, 320, 240, -0.5, 0.0, 0.0, 0.0};
  double undistorted[2];
  const double reachable[2] = {0.54, 0.0};
  ASSERT_TRUE(PinholeRadtanModel::Undistort(params, reachable, undistorted));
  EXPECT_LT(undistorted[0], std::sqrt(2.0 / 3.0));  // the branch before the fold
  double back[2];
  PinholeRadtanModel::Distort(params, undistorted, back);
  EXPECT_NEAR(back[0], 0.54, 1e-15);
  const double unreachable[2] = {0.6, 0.0};
  EXPECT_FALSE(PinholeRadtanModel::Undistort(params, unreachable, undistorted));
}

TEST(CameraModels, ProjectRejectsPointsNotInFront) {
  const Camera radtan = testing::EurocRadtanCamera();
  const Camera equi = testing::WideEquidistantCamera();
  for (const Camera& camera : {radtan, equi}) {
    Eigen::Vector2d pixel(7.0, 8.0);
    EXPECT_FALSE(camera.Project(Eigen::Vector3d(0.1, 0.2, 0.0), &pixel));
    EXPECT_FALSE(camera.Project(Eigen::Vector3d(0.1, 0.2, -1.0), &pixel));
    EXPECT_FALSE(camera.Project(Eigen::Vector3d(0.1, 0.2, std::nan("")), &pixel));
    EXPECT_EQ(pixel, Eigen::Vector2d(7.0, 8.0));  // untouched
    EXPECT_THROW(camera.Project(Eigen::Vector3d(0.0, 0.0, -1.0)), CheckError);
  }
}

TEST(CameraModels, PrincipalPointProjectsOnAxis) {
  for (const Camera& camera : {testing::EurocRadtanCamera(), testing::WideEquidistantCamera()}) {
    const Eigen::Vector2d pixel = camera.Project(Eigen::Vector3d(0.0, 0.0, 2.0));
    EXPECT_EQ(pixel, Eigen::Vector2d(camera.cx(), camera.cy()));
    Eigen::Vector3d ray;
    ASSERT_TRUE(camera.Unproject(pixel, &ray));
    EXPECT_EQ(ray, Eigen::Vector3d(0.0, 0.0, 1.0));
  }
}

}  // namespace
}  // namespace rigcal
