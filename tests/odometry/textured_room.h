// Test scenes for the visual odometry: a box-shaped room whose six walls carry
// rich deterministic textures (multi-octave value noise plus random filled
// shapes), rendered by ray casting through rigcal's Camera (any model, so
// radtan images come out distorted exactly as Camera::Project says), with
// supersampling, Gaussian blur and sensor noise. Also the smooth test
// trajectory and a helper that writes a sequence as PNG files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "rigcal/camera/camera.h"
#include "rigcal/geometry/rigid3.h"

namespace rigcal::testing {

// A texture of `width` x `height` texels, CV_32F grey levels in [0, 255]:
// value noise over octaves of 8..256 texels plus ~1 filled shape (rectangle,
// triangle, disc, random grey) per 50x50 texels, slightly smoothed.
cv::Mat MakeRichTexture(int width, int height, uint64_t seed);

struct RenderOptions {
  int supersampling = 2;      // s x s rays per pixel, averaged
  double blur_sigma_px = 0.5; // Gaussian blur after sampling, pixels (0 = none)
  double noise_sigma = 2.0;   // additive Gaussian noise, grey levels
};

class TexturedRoom {
 public:
  // The box [min_corner, max_corner] (metres, world frame; cameras stay
  // inside), walls textured at `texel_m` metres per texel with seeds derived
  // from `seed`.
  TexturedRoom(const Eigen::Vector3d& min_corner, const Eigen::Vector3d& max_corner,
               double texel_m, uint64_t seed);

  // 8-bit grey image of `camera` at `world_from_cam` (T_world_cam). Noise from
  // `noise_seed`. Pixels whose ray the model cannot unproject are black.
  cv::Mat Render(const Camera& camera, const Rigid3& world_from_cam, const RenderOptions& options,
                 uint64_t noise_seed) const;

  // Distance along the optical axis to the wall it hits, metres.
  double AxisDepth(const Rigid3& world_from_cam) const;
  // The world point (metres) where the ray `ray_in_cam` of the camera at
  // `world_from_cam` hits a wall.
  Eigen::Vector3d Intersect(const Rigid3& world_from_cam, const Eigen::Vector3d& ray_in_cam) const;

 private:
  // Ray-box exit: distance and the texture value where `ray` (world) from
  // `origin` leaves the box.
  float Sample(const Eigen::Vector3f& origin, const Eigen::Vector3f& ray) const;

  Eigen::Vector3d min_;
  Eigen::Vector3d max_;
  double texel_m_;
  cv::Mat textures_[6];  // wall 2*axis + (0: min side, 1: max side)
};

// The test trajectory T_world_cam for frame i of `frames`: yaw +-35 deg
// (period 90 frames), pitch +-18 deg (60), roll +-8 deg (75) and a smooth
// translation of +-12 / 6 / 10 cm, camera looking along +z at the start.
// `amplitude_scale` multiplies the rotation amplitudes, `translation_scale`
// the translations (0 = pure rotation).
std::vector<Rigid3> SmoothTrajectory(int frames, double amplitude_scale = 1.0,
                                     double translation_scale = 1.0);

// The room of the odometry tests: x in [-2, 2.2], y in [-1.4, 1.5] (y down),
// z in [-2.5, 3.2] metres, 3 mm texels.
TexturedRoom MakeTestRoom(uint64_t seed = 7);

// Renders `poses` into `dir` as frame_0000.png, ...; fills ids ("0000", ...)
// and paths.
void WriteSequence(const TexturedRoom& room, const Camera& camera, const std::vector<Rigid3>& poses,
                   const std::string& dir, const RenderOptions& options, uint64_t noise_seed,
                   std::vector<std::string>* ids, std::vector<std::string>* paths);

// The EuRoC-like cameras: 752x480, fx 458.654, fy 457.296, cx 367.215, cy 248.375;
// radtan k1 -0.28340811, k2 0.07395907, p1 0.00019359, p2 1.76187114e-05, or no distortion.
Camera EurocCamera(bool with_distortion);

}  // namespace rigcal::testing
