// Inverse-mapping renderer: for every output pixel, the rays through its four
// corners are intersected with each board plane and each scene plane
// (plane_texture.h), and the printed texture is integrated exactly over the
// footprint (coverage.h); surfaces are composited front to back by their
// depth along the pixel-centre ray (the nearest surface wins; a partly
// covered pixel mixes by coverage), and what no surface covers shows a
// procedural background at infinity seen along the pixel-centre ray. Image
// effects (vignetting, Gaussian blur, exposure, additive noise) follow, then
// 8-bit quantisation. Every step is deterministic: the same inputs and seed
// give bit-identical pixels whatever the thread count.
//
// Pixel convention: OpenCV's (camera_models.h), the centre of the top-left
// pixel is (0, 0). Radiance is linear in [0, 1]; grey = 255 * radiance.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "rigcal/board/board.h"
#include "rigcal/camera/camera.h"
#include "rigcal/geometry/rigid3.h"
#include "rigcal/render/board_texture.h"

namespace rigcal {

// Unit viewing rays (camera frame) of a camera's pixel corners, computed once
// per camera and shared by all its frames.
class CameraRayMap {
 public:
  // Unprojects the (width+1) x (height+1) pixel corners and the pixel centres,
  // using up to `num_threads` threads. Requires a valid camera (Check()).
  explicit CameraRayMap(const Camera& camera, int num_threads = 1);

  const Camera& camera() const { return camera_; }
  // Ray through pixel corner (u - 0.5, v - 0.5), u in 0..width, v in 0..height;
  // false when the model cannot unproject it (outside a fisheye's image circle).
  bool CornerRay(int u, int v, Eigen::Vector3d* ray) const;
  bool CenterRay(int u, int v, Eigen::Vector3d* ray) const;

 private:
  Camera camera_;
  std::vector<Eigen::Vector3d> corner_rays_;  // (height+1) rows of (width+1)
  std::vector<Eigen::Vector3d> center_rays_;  // height rows of width
  std::vector<uint8_t> corner_valid_, center_valid_;
};

// Procedural background at infinity: fractal value noise over the viewing
// direction in the world frame (never flat; features from ~0.5 rad down to
// ~0.015 rad, a few pixels at usual focal lengths), determined by `seed`.
class BackgroundTexture {
 public:
  explicit BackgroundTexture(uint64_t seed);
  // Radiance in [0.02, 0.98] along the unit direction `direction_in_world`.
  double Radiance(const Eigen::Vector3d& direction_in_world) const;

 private:
  std::vector<float> table_;  // lattice values
  uint32_t octave_salts_[5];
};

// One board in front of a camera.
struct BoardView {
  const Board* board = nullptr;
  const BoardTexture* texture = nullptr;
  Rigid3 T_cam_board;  // maps board points into the camera frame
};

// One textured scene plane in front of a camera: `texture` covers its
// rectangle [0, w] x [0, h] of the plane z = 0 (MakePlaneTexture) and shows
// on both sides (mirrored from behind).
struct PlaneView {
  const BoardTexture* texture = nullptr;
  Rigid3 T_cam_plane;  // maps plane points into the camera frame
};

// Linear radiance image, row-major, width * height values in [0, 1].
// `R_world_cam` orients the background. Uses one thread (frames are the
// unit of parallelism). Without planes the pixels are exactly those of the
// boards-only overload.
std::vector<double> RenderRadiance(const CameraRayMap& rays, const std::vector<BoardView>& boards,
                                   const std::vector<PlaneView>& planes,
                                   const Eigen::Matrix3d& R_world_cam,
                                   const BackgroundTexture& background);
std::vector<double> RenderRadiance(const CameraRayMap& rays, const std::vector<BoardView>& boards,
                                   const Eigen::Matrix3d& R_world_cam,
                                   const BackgroundTexture& background);

// Distance (metres) from the camera centre along the unit ray `ray_in_cam`
// to the nearest board sheet (either side) or scene plane it meets;
// +infinity when it meets none.
double SurfaceRange(const std::vector<BoardView>& boards, const std::vector<PlaneView>& planes,
                    const Eigen::Vector3d& ray_in_cam);

// Ground-truth range image, row-major: the distance (metres, from the camera
// centre along the unit pixel-centre ray) to the nearest board sheet (either
// side) or scene plane; +infinity where the ray meets only the background,
// NaN where the model cannot unproject the pixel centre.
std::vector<double> RenderRange(const CameraRayMap& rays, const std::vector<BoardView>& boards,
                                const std::vector<PlaneView>& planes);

struct ImageEffects {
  double blur_sigma = 0.0;   // Gaussian blur standard deviation, pixels, >= 0 (0: none)
  double noise_sigma = 0.0;  // additive Gaussian noise, grey levels (of 255), >= 0
  // Radial fall-off: gain 1 - vignetting * (r / r_corner)^2, r from the image
  // centre, r_corner its distance to an image corner; in [0, 1).
  double vignetting = 0.0;
  double exposure = 1.0;     // gain on the radiance, > 0 (values clip at 255)
  // Throws InputError (field = the scene key, e.g. "image.blur_sigma").
  void Check() const;
};

// 8-bit grayscale image, row-major.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;
};

// Applies, in this order, vignetting, blur (separable, kernel radius
// ceil(4 sigma), mirrored border), exposure, noise (rigcal::Random seeded
// with `noise_seed`) and rounding to 0..255.
GrayImage ApplyEffects(const std::vector<double>& radiance, int width, int height,
                       const ImageEffects& effects, uint64_t noise_seed);

// A board corner's true image position.
struct CornerTruth {
  int board_id = 0;
  int corner_id = 0;
  Eigen::Vector2d pixel;  // OpenCV convention
};

// Corners of `boards` that `camera` sees: in front of the camera, on the
// printed side of their board (camera centre at board z > 0), projecting into
// the image at least `border_px` inside its edges, where the unprojected
// pixel gives back the corner's ray (no radtan fold), and not hidden behind
// another board's sheet or a scene plane. Pixel = camera.Project(T_cam_board * point).
std::vector<CornerTruth> VisibleCorners(const Camera& camera, const std::vector<BoardView>& boards,
                                        const std::vector<PlaneView>& planes,
                                        double border_px = 0.0);
std::vector<CornerTruth> VisibleCorners(const Camera& camera, const std::vector<BoardView>& boards,
                                        double border_px = 0.0);

// splitmix64 mixing of a seed with up to three indices: the per-image noise
// seed and other derived seeds.
uint64_t MixSeed(uint64_t seed, uint64_t a, uint64_t b = 0, uint64_t c = 0);

}  // namespace rigcal
