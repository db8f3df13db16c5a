// The odometry's adjustment and its gauge-fixed pose covariance alone, on
// synthetic observations (no images): the cost functor's derivatives, and a
// Monte Carlo of the covariances' honesty (NEES of relative motions) under
// independent pixel noise and under noise that drifts along each track.
// Includes the module's private headers (src/odometry).
#include "bundle_adjustment.h"

#include <cmath>
#include <iostream>
#include <vector>

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include "point_reprojection_error.h"
#include "rigcal/geometry/se3_manifold.h"
#include "rigcal/util/random.h"
#include "textured_room.h"

namespace rigcal {
namespace {

template <typename Model>
void CheckFunctorDerivatives(const Camera& camera) {
  const Rigid3 cam_from_world(Eigen::Quaterniond(0.9, 0.1, -0.2, 0.3), Eigen::Vector3d(0.1, -0.2, 0.3));
  const Eigen::Vector3d point(0.4, -0.3, 2.5);
  const Eigen::Vector2d pixel(300.0, 200.0);
  std::unique_ptr<ceres::CostFunction> cost(
      vo::PointReprojectionError<Model>::Create(camera.params.data(), pixel));
  std::array<double, 7> pose = PackRigid3(cam_from_world);
  std::array<double, 3> p = {point.x(), point.y(), point.z()};
  const double* parameters[2] = {pose.data(), p.data()};
  Se3LeftManifold manifold;
  std::vector<const ceres::Manifold*> manifolds = {&manifold, nullptr};
  ceres::NumericDiffOptions numeric;
  ceres::GradientChecker checker(cost.get(), &manifolds, numeric);
  ceres::GradientChecker::ProbeResults results;
  // Forward differences through the manifold's exponential reach ~1e-5.
  EXPECT_TRUE(checker.Probe(parameters, 1e-4, &results)) << results.error_log;
  // The residual is the camera model's projection minus the pixel.
  double residual[2];
  ASSERT_TRUE(cost->Evaluate(parameters, residual, nullptr));
  const Eigen::Vector2d projected = camera.Project(cam_from_world * point);
  EXPECT_NEAR(residual[0], projected.x() - pixel.x(), 1e-9);
  EXPECT_NEAR(residual[1], projected.y() - pixel.y(), 1e-9);
}

TEST(PointReprojectionError, DerivativesMatchNumericOnes) {
  CheckFunctorDerivatives<PinholeRadtanModel>(testing::EurocCamera(true));
  Camera fisheye;
  fisheye.model_id = CameraModelId::kPinholeEquidistant;
  fisheye.width = 752;
  fisheye.height = 480;
  fisheye.params = {350.0, 351.0, 376.0, 240.0, -0.01, 0.02, -0.005, 0.001};
  CheckFunctorDerivatives<PinholeEquidistantModel>(fisheye);
}

// A synthetic map: `frames` poses of the test trajectory (every 3rd frame),
// wall points seen from frame 0 on a grid, observed where they project
// inside the image.
struct Scene {
  Camera camera;
  std::vector<Rigid3> cam_from_world;
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<int>> frames_of_point;
};

Scene MakeScene(bool distortion, int frames) {
  Scene scene;
  scene.camera = testing::EurocCamera(distortion);
  const std::vector<Rigid3> trajectory = testing::SmoothTrajectory(3 * frames);
  for (int f = 0; f < frames; ++f) scene.cam_from_world.push_back(trajectory[3 * f].Inverse());
  const testing::TexturedRoom room(Eigen::Vector3d(-2.0, -1.4, -2.5), Eigen::Vector3d(2.2, 1.5, 3.2),
                                   0.05, 1);
  for (int f = 0; f < frames; f += 4) {
    for (int v = 30; v < 480; v += 40) {
      for (int u = 30; u < 752; u += 40) {
        Eigen::Vector3d ray;
        if (!scene.camera.Unproject(Eigen::Vector2d(u + 7 * f, v + 3 * f), &ray)) continue;
        const Eigen::Vector3d point = room.Intersect(trajectory[3 * f], ray);
        std::vector<int> seen;
        for (int g = 0; g < frames; ++g) {
          Eigen::Vector2d pixel;
          const Eigen::Vector3d in_cam = scene.cam_from_world[g] * point;
          if (scene.camera.Project(in_cam, &pixel) && scene.camera.IsInImage(pixel)) {
            seen.push_back(g);
          }
        }
        if (seen.size() >= 3) {
          scene.points.push_back(point);
          scene.frames_of_point.push_back(seen);
        }
      }
    }
  }
  return scene;
}

struct Nees {
  double independent = 0.0;
  double clustered = 0.0;
  int count = 0;
};

// One trial: noisy observations (white sigma_px plus a random walk of step
// drift_px along each track), adjustment from a perturbed start, gauge
// (frame 0 fixed, |c_4 - c_0| true), NEES of the motions 0->k and k->k+5.
Nees RunTrial(const Scene& scene, double sigma_px, double drift_px, Random& rng) {
  const int frames = static_cast<int>(scene.cam_from_world.size());
  vo::Map map;
  map.frames.resize(frames);
  for (int f = 0; f < frames; ++f) {
    vo::Frame& frame = map.frames[f];
    frame.readable = frame.localised = true;
    Vector6d delta;
    for (int i = 0; i < 6; ++i) delta[i] = rng.Normal(f == 0 ? 0.0 : (i < 3 ? 2e-3 : 5e-3));
    frame.cam_from_world = ExpSE3(delta) * scene.cam_from_world[f];
  }
  for (size_t i = 0; i < scene.points.size(); ++i) {
    vo::Track track;
    Eigen::Vector2d walk = Eigen::Vector2d::Zero();
    for (int f : scene.frames_of_point[i]) {
      walk += Eigen::Vector2d(rng.Normal(drift_px), rng.Normal(drift_px));
      vo::Observation o;
      o.frame = f;
      o.pixel = scene.camera.Project(scene.cam_from_world[f] * scene.points[i]) + walk +
                Eigen::Vector2d(rng.Normal(sigma_px), rng.Normal(sigma_px));
      scene.camera.UnprojectToNormalized(o.pixel, &o.normalized);
      track.observations.push_back(o);
      map.frames[f].tracks.push_back(static_cast<int>(i));
    }
    track.has_point = true;
    track.point_in_world =
        scene.points[i] + Eigen::Vector3d(rng.Normal(0.02), rng.Normal(0.02), rng.Normal(0.02));
    map.tracks.push_back(track);
  }
  std::vector<int> variable, all_frames, all_tracks;
  for (int f = 0; f < frames; ++f) {
    all_frames.push_back(f);
    if (f > 0) variable.push_back(f);
  }
  for (size_t i = 0; i < map.tracks.size(); ++i) all_tracks.push_back(static_cast<int>(i));
  vo::BundleAdjust(scene.camera, variable, {0}, all_tracks, false, {10.0, 50}, &map);
  // Gauge: rescale about frame 0's centre so that |c_4 - c_0| is the truth's.
  const Eigen::Vector3d c0 = vo::CameraCentre(map.frames[0]);
  const double k = (scene.cam_from_world[4].Inverse().translation -
                    scene.cam_from_world[0].Inverse().translation).norm() /
                   (vo::CameraCentre(map.frames[4]) - c0).norm();
  for (vo::Frame& frame : map.frames) {
    const Rigid3 world_from_cam = frame.cam_from_world.Inverse();
    frame.cam_from_world =
        Rigid3(world_from_cam.rotation, c0 + k * (world_from_cam.translation - c0)).Inverse();
  }
  for (vo::Track& track : map.tracks) track.point_in_world = c0 + k * (track.point_in_world - c0);
  const vo::PoseCovariance cov =
      vo::ComputePoseCovariance(scene.camera, map, all_frames, 0, 4, 10.0, sigma_px);
  Nees nees;
  auto add = [&](int a, int b) {
    const Rigid3 estimated = map.frames[a].cam_from_world * map.frames[b].cam_from_world.Inverse();
    const Rigid3 truth = scene.cam_from_world[a] * scene.cam_from_world[b].Inverse();
    // Motion M = P_a^-1 P_b with P = T_world_cam: D = Ad(P_a^-1) [-I  I].
    const Rigid3 p_a_inverse = map.frames[a].cam_from_world;
    const Matrix6d j = Adjoint(p_a_inverse);
    for (const Eigen::MatrixXd* joint : {&cov.independent, &cov.clustered}) {
      const Matrix6d sab = joint->block<6, 6>(6 * a, 6 * b);
      const Matrix6d m = j * (joint->block<6, 6>(6 * a, 6 * a) + joint->block<6, 6>(6 * b, 6 * b) -
                              sab - sab.transpose()) *
                         j.transpose();
      const Vector6d e = LogSE3(estimated * truth.Inverse());
      (joint == &cov.independent ? nees.independent : nees.clustered) += e.dot(m.ldlt().solve(e));
    }
    ++nees.count;
  };
  for (int b : {1, 2, 8, 11}) add(0, b);
  for (int a : {1, 3, 5, 6}) add(a, a + 5);
  return nees;
}

void MonteCarlo(bool distortion, double sigma_px, double drift_px, double* independent,
                double* clustered) {
  const Scene scene = MakeScene(distortion, 12);
  Random rng(distortion ? 11 : 12);
  Nees total;
  const int trials = 60;
  for (int t = 0; t < trials; ++t) {
    const Nees nees = RunTrial(scene, sigma_px, drift_px, rng);
    total.independent += nees.independent;
    total.clustered += nees.clustered;
    total.count += nees.count;
  }
  *independent = total.independent / total.count;
  *clustered = total.clustered / total.count;
  std::cout << (distortion ? "radtan" : "pinhole") << " sigma " << sigma_px << " px, drift "
            << drift_px << " px/frame, " << scene.points.size() << " points: mean NEES independent "
            << *independent << ", clustered " << *clustered << " (expected 6)\n";
}

TEST(PoseCovariance, HonestUnderIndependentNoise) {
  for (bool distortion : {false, true}) {
    double independent = 0.0, clustered = 0.0;
    MonteCarlo(distortion, 0.2, 0.0, &independent, &clustered);
    // 480 motions over 60 trials (correlated within a trial): ~6 +- 0.6.
    EXPECT_NEAR(independent, 6.0, 1.0);
    EXPECT_NEAR(clustered, 6.0, 1.2);
  }
}

TEST(PoseCovariance, ClusteredStaysHonestWhenErrorsDriftAlongTracks) {
  for (bool distortion : {false, true}) {
    double independent = 0.0, clustered = 0.0;
    MonteCarlo(distortion, 0.05, 0.05, &independent, &clustered);
    EXPECT_GT(independent, 9.0);  // independent noise is overconfident here
    EXPECT_NEAR(clustered, 6.0, 1.5);
  }
}

}  // namespace
}  // namespace rigcal
