#include "rigcal/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rigcal/render/coverage.h"
#include "rigcal/util/error.h"
#include "rigcal/util/parallel.h"
#include "rigcal/util/random.h"

namespace rigcal {
namespace {

uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Value noise on the integer lattice, trilinear with smoothstep weights, in
// [0, 1): lattice values come from a 64K table of seeded uniforms indexed by
// a hash of the lattice point.
constexpr int kNoiseTableBits = 16;

double ValueNoise(const Eigen::Vector3d& p, const std::vector<float>& table, uint32_t salt) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const uint32_t ix = static_cast<uint32_t>(static_cast<int64_t>(fx)),
                 iy = static_cast<uint32_t>(static_cast<int64_t>(fy)),
                 iz = static_cast<uint32_t>(static_cast<int64_t>(fz));
  auto smooth = [](double t) { return t * t * (3.0 - 2.0 * t); };
  const double wx = smooth(p.x() - fx), wy = smooth(p.y() - fy), wz = smooth(p.z() - fz);
  auto lattice = [&](uint32_t x, uint32_t y, uint32_t z) {
    uint32_t h = (x * 0x8da6b343u) ^ (y * 0xd8163841u) ^ (z * 0xcb1ab31fu) ^ salt;
    h ^= h >> 15;
    h *= 0x2c1b3c6du;
    h ^= h >> 12;
    return static_cast<double>(table[h >> (32 - kNoiseTableBits)]);
  };
  const double c00 = lattice(ix, iy, iz) * (1 - wx) + lattice(ix + 1, iy, iz) * wx;
  const double c10 = lattice(ix, iy + 1, iz) * (1 - wx) + lattice(ix + 1, iy + 1, iz) * wx;
  const double c01 = lattice(ix, iy, iz + 1) * (1 - wx) + lattice(ix + 1, iy, iz + 1) * wx;
  const double c11 = lattice(ix, iy + 1, iz + 1) * (1 - wx) + lattice(ix + 1, iy + 1, iz + 1) * wx;
  return (c00 * (1 - wy) + c10 * wy) * (1 - wz) + (c01 * (1 - wy) + c11 * wy) * wz;
}

struct PlaneHit {
  Eigen::Vector2d point;
  bool valid = false;
};

// Intersection of the ray `ray_in_cam` from the camera centre with the board
// plane z = 0; the camera centre is `center_in_board`.
PlaneHit IntersectBoard(const Eigen::Matrix3d& R_board_cam, const Eigen::Vector3d& center_in_board,
                        const Eigen::Vector3d& ray_in_cam, double* depth = nullptr) {
  PlaneHit hit;
  const Eigen::Vector3d d = R_board_cam * ray_in_cam;
  const double t = -center_in_board.z() / d.z();
  if (!(t > 0.0) || !std::isfinite(t)) return hit;
  hit.point = center_in_board.head<2>() + t * d.head<2>();
  hit.valid = true;
  if (depth) *depth = t;
  return hit;
}

int MirrorIndex(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
  return i;
}

void GaussianBlur(std::vector<double>* image, int width, int height, double sigma) {
  const int radius = static_cast<int>(std::ceil(4.0 * sigma));
  std::vector<double> kernel(2 * radius + 1);
  double sum = 0.0;
  for (int i = -radius; i <= radius; ++i) {
    kernel[i + radius] = std::exp(-0.5 * i * i / (sigma * sigma));
    sum += kernel[i + radius];
  }
  for (double& k : kernel) k /= sum;
  std::vector<double> tmp(image->size());
  const std::vector<double>& in = *image;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      double acc = 0.0;
      for (int i = -radius; i <= radius; ++i) {
        acc += kernel[i + radius] * in[static_cast<size_t>(v) * width + MirrorIndex(u + i, width)];
      }
      tmp[static_cast<size_t>(v) * width + u] = acc;
    }
  }
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      double acc = 0.0;
      for (int i = -radius; i <= radius; ++i) {
        acc += kernel[i + radius] * tmp[static_cast<size_t>(MirrorIndex(v + i, height)) * width + u];
      }
      (*image)[static_cast<size_t>(v) * width + u] = acc;
    }
  }
}

}  // namespace

uint64_t MixSeed(uint64_t seed, uint64_t a, uint64_t b, uint64_t c) {
  uint64_t h = SplitMix64(seed);
  h = SplitMix64(h ^ a);
  h = SplitMix64(h ^ b);
  return SplitMix64(h ^ c);
}

CameraRayMap::CameraRayMap(const Camera& camera, int num_threads) : camera_(camera) {
  camera_.Check();
  const int w = camera_.width, h = camera_.height;
  corner_rays_.resize(static_cast<size_t>(w + 1) * (h + 1));
  corner_valid_.assign(corner_rays_.size(), 0);
  center_rays_.resize(static_cast<size_t>(w) * h);
  center_valid_.assign(center_rays_.size(), 0);
  ParallelFor(h + 1, num_threads, [&](int v) {
    for (int u = 0; u <= w; ++u) {
      const size_t i = static_cast<size_t>(v) * (w + 1) + u;
      corner_valid_[i] = camera_.Unproject(Eigen::Vector2d(u - 0.5, v - 0.5), &corner_rays_[i]);
      if (v < h && u < w) {
        const size_t j = static_cast<size_t>(v) * w + u;
        center_valid_[j] = camera_.Unproject(Eigen::Vector2d(u, v), &center_rays_[j]);
      }
    }
  });
}

bool CameraRayMap::CornerRay(int u, int v, Eigen::Vector3d* ray) const {
  const size_t i = static_cast<size_t>(v) * (camera_.width + 1) + u;
  if (!corner_valid_[i]) return false;
  *ray = corner_rays_[i];
  return true;
}

bool CameraRayMap::CenterRay(int u, int v, Eigen::Vector3d* ray) const {
  const size_t i = static_cast<size_t>(v) * camera_.width + u;
  if (!center_valid_[i]) return false;
  *ray = center_rays_[i];
  return true;
}

BackgroundTexture::BackgroundTexture(uint64_t seed) : table_(size_t{1} << kNoiseTableBits) {
  Random rng(MixSeed(seed, 0x7ab1eULL));
  for (float& value : table_) value = static_cast<float>(rng.Uniform());
  for (int o = 0; o < 5; ++o) {
    octave_salts_[o] = static_cast<uint32_t>(MixSeed(seed, static_cast<uint64_t>(o)) >> 32);
  }
}

double BackgroundTexture::Radiance(const Eigen::Vector3d& direction_in_world) const {
  // Octaves of value noise over the direction (frequency in cycles per radian, roughly).
  static constexpr double kFrequency[5] = {2.0, 5.0, 13.0, 31.0, 67.0};
  static constexpr double kAmplitude[5] = {0.45, 0.3, 0.2, 0.14, 0.1};
  double value = 0.45;
  for (int o = 0; o < 5; ++o) {
    const double n = ValueNoise(kFrequency[o] * direction_in_world + Eigen::Vector3d(o, 2 * o, 3 * o),
                                table_, octave_salts_[o]);
    if (o == 1) {
      // One octave posterised into soft-edged blobs: object-like edges, not only haze.
      const double t = std::clamp((n - 0.45) / 0.1, 0.0, 1.0);
      value += kAmplitude[o] * (t * t * (3.0 - 2.0 * t) - 0.5);
    } else {
      value += kAmplitude[o] * (n - 0.5);
    }
  }
  return std::clamp(value, 0.02, 0.98);
}

namespace {

// A textured plane (board sheet or scene plane) as seen by one camera.
struct Surface {
  const BoardTexture* texture = nullptr;
  Eigen::Matrix3d R_surface_cam;
  Eigen::Vector3d center_in_surface;
  bool back_side = false;  // render texture->back_albedo instead of the texture
};

std::vector<Surface> MakeSurfaces(const std::vector<BoardView>& boards,
                                  const std::vector<PlaneView>& planes) {
  std::vector<Surface> surfaces;
  for (const BoardView& board : boards) {
    const Rigid3 T_board_cam = board.T_cam_board.Inverse();
    surfaces.push_back({board.texture, T_board_cam.RotationMatrix(), T_board_cam.translation,
                        T_board_cam.translation.z() < 0.0});
  }
  for (const PlaneView& plane : planes) {
    const Rigid3 T_plane_cam = plane.T_cam_plane.Inverse();
    surfaces.push_back(
        {plane.texture, T_plane_cam.RotationMatrix(), T_plane_cam.translation, false});
  }
  return surfaces;
}

// Range to the nearest surface along `ray` (+infinity when none).
double NearestRange(const std::vector<Surface>& surfaces, const Eigen::Vector3d& ray) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const Surface& s : surfaces) {
    double depth = 0.0;
    const PlaneHit hit = IntersectBoard(s.R_surface_cam, s.center_in_surface, ray, &depth);
    if (hit.valid && depth < nearest && s.texture->Contains(hit.point.x(), hit.point.y())) {
      nearest = depth;
    }
  }
  return nearest;
}

}  // namespace

std::vector<double> RenderRadiance(const CameraRayMap& rays, const std::vector<BoardView>& boards,
                                   const Eigen::Matrix3d& R_world_cam,
                                   const BackgroundTexture& background) {
  return RenderRadiance(rays, boards, {}, R_world_cam, background);
}

std::vector<double> RenderRadiance(const CameraRayMap& rays, const std::vector<BoardView>& boards,
                                   const std::vector<PlaneView>& planes,
                                   const Eigen::Matrix3d& R_world_cam,
                                   const BackgroundTexture& background) {
  const int w = rays.camera().width, h = rays.camera().height;
  const std::vector<Surface> surfaces = MakeSurfaces(boards, planes);
  const int num_surfaces = static_cast<int>(surfaces.size());
  // Plane hits of one row of pixel corners, per surface: rows v (top) and v + 1.
  std::vector<std::vector<PlaneHit>> top(num_surfaces, std::vector<PlaneHit>(w + 1)), bottom = top;
  std::vector<uint8_t> top_valid(w + 1), bottom_valid(w + 1);
  auto fill_row = [&](int v, std::vector<std::vector<PlaneHit>>* hits, std::vector<uint8_t>* valid) {
    Eigen::Vector3d ray = Eigen::Vector3d::Zero();
    for (int u = 0; u <= w; ++u) {
      (*valid)[u] = rays.CornerRay(u, v, &ray);
      for (int k = 0; k < num_surfaces; ++k) {
        (*hits)[k][u] = (*valid)[u] ? IntersectBoard(surfaces[k].R_surface_cam,
                                                     surfaces[k].center_in_surface, ray)
                                    : PlaneHit();
      }
    }
  };
  fill_row(0, &top, &top_valid);
  std::vector<double> radiance(static_cast<size_t>(w) * h, 0.0);
  struct Layer {
    double depth, coverage, albedo;
  };
  std::vector<Layer> layers;
  for (int v = 0; v < h; ++v) {
    fill_row(v + 1, &bottom, &bottom_valid);
    for (int u = 0; u < w; ++u) {
      Eigen::Vector3d center_ray;
      if (!rays.CenterRay(u, v, &center_ray) || !top_valid[u] || !top_valid[u + 1] ||
          !bottom_valid[u] || !bottom_valid[u + 1]) {
        continue;  // outside the model's image (fisheye circle): black
      }
      layers.clear();
      for (int k = 0; k < num_surfaces; ++k) {
        const Surface& s = surfaces[k];
        double depth = 0.0;
        const PlaneHit center =
            IntersectBoard(s.R_surface_cam, s.center_in_surface, center_ray, &depth);
        const PlaneHit& a = top[k][u];
        const PlaneHit& b = top[k][u + 1];
        const PlaneHit& c = bottom[k][u + 1];
        const PlaneHit& d = bottom[k][u];
        const BoardTexture& texture = *s.texture;
        if (a.valid && b.valid && c.valid && d.valid && center.valid) {
          const FootprintIntegral f =
              IntegrateFootprint(texture, {a.point, b.point, c.point, d.point}, s.back_side);
          if (f.covered_area > 0.0) layers.push_back({depth, f.Coverage(), f.MeanAlbedo()});
        } else if (center.valid && texture.Contains(center.point.x(), center.point.y())) {
          // Footprint straddles the plane's horizon: point sample.
          layers.push_back({depth, 1.0,
                            s.back_side ? texture.back_albedo
                                        : texture.AlbedoAt(center.point.x(), center.point.y())});
        }
      }
      std::sort(layers.begin(), layers.end(),
                [](const Layer& x, const Layer& y) { return x.depth < y.depth; });
      double value = 0.0, remaining = 1.0;
      for (const Layer& layer : layers) {
        value += remaining * layer.coverage * layer.albedo;
        remaining *= 1.0 - layer.coverage;
      }
      if (remaining > 1e-12) value += remaining * background.Radiance(R_world_cam * center_ray);
      radiance[static_cast<size_t>(v) * w + u] = value;
    }
    std::swap(top, bottom);
    std::swap(top_valid, bottom_valid);
  }
  return radiance;
}

double SurfaceRange(const std::vector<BoardView>& boards, const std::vector<PlaneView>& planes,
                    const Eigen::Vector3d& ray_in_cam) {
  return NearestRange(MakeSurfaces(boards, planes), ray_in_cam);
}

std::vector<double> RenderRange(const CameraRayMap& rays, const std::vector<BoardView>& boards,
                                const std::vector<PlaneView>& planes) {
  const int w = rays.camera().width, h = rays.camera().height;
  const std::vector<Surface> surfaces = MakeSurfaces(boards, planes);
  std::vector<double> range(static_cast<size_t>(w) * h, std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d ray;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      if (rays.CenterRay(u, v, &ray))
        range[static_cast<size_t>(v) * w + u] = NearestRange(surfaces, ray);
    }
  }
  return range;
}

void ImageEffects::Check() const {
  auto fail = [](const char* field, double value, const char* expected) {
    throw InputError("", field, "is " + std::to_string(value) + "; expected " + expected);
  };
  if (!(blur_sigma >= 0.0 && blur_sigma <= 20.0)) fail("image.blur_sigma", blur_sigma, "0..20 pixels");
  if (!(noise_sigma >= 0.0 && noise_sigma <= 100.0)) {
    fail("image.noise_sigma", noise_sigma, "0..100 grey levels");
  }
  if (!(vignetting >= 0.0 && vignetting < 1.0)) fail("image.vignetting", vignetting, "a value in [0, 1)");
  if (!(exposure > 0.0 && exposure <= 100.0)) fail("image.exposure", exposure, "a gain in (0, 100]");
}

GrayImage ApplyEffects(const std::vector<double>& radiance, int width, int height,
                       const ImageEffects& effects, uint64_t noise_seed) {
  RIGCAL_CHECK_EQ(radiance.size(), static_cast<size_t>(width) * height);
  std::vector<double> image = radiance;
  if (effects.vignetting > 0.0) {
    const double cx = 0.5 * (width - 1), cy = 0.5 * (height - 1);
    const double r2_corner = std::max(cx * cx + cy * cy, 1.0);
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        const double r2 = (u - cx) * (u - cx) + (v - cy) * (v - cy);
        image[static_cast<size_t>(v) * width + u] *= 1.0 - effects.vignetting * r2 / r2_corner;
      }
    }
  }
  if (effects.blur_sigma > 0.0) GaussianBlur(&image, width, height, effects.blur_sigma);
  GrayImage out;
  out.width = width;
  out.height = height;
  out.pixels.resize(image.size());
  Random rng(noise_seed);
  for (size_t i = 0; i < image.size(); ++i) {
    double value = 255.0 * effects.exposure * image[i];
    if (effects.noise_sigma > 0.0) value += rng.Normal(effects.noise_sigma);
    out.pixels[i] = static_cast<uint8_t>(std::clamp(std::floor(value + 0.5), 0.0, 255.0));
  }
  return out;
}

std::vector<CornerTruth> VisibleCorners(const Camera& camera, const std::vector<BoardView>& boards,
                                        double border_px) {
  return VisibleCorners(camera, boards, std::vector<PlaneView>(), border_px);
}

std::vector<CornerTruth> VisibleCorners(const Camera& camera, const std::vector<BoardView>& boards,
                                        const std::vector<PlaneView>& planes, double border_px) {
  std::vector<CornerTruth> corners;
  for (size_t k = 0; k < boards.size(); ++k) {
    const Rigid3& T_cam_board = boards[k].T_cam_board;
    if (T_cam_board.Inverse().translation.z() <= 0.0) continue;  // back side or edge-on
    // Every other board sheet and every scene plane can hide this board's corners.
    std::vector<BoardView> others;
    for (size_t j = 0; j < boards.size(); ++j) {
      if (j != k) others.push_back(boards[j]);
    }
    const std::vector<Surface> occluders = MakeSurfaces(others, planes);
    for (const auto& [corner_id, point] : boards[k].board->corners()) {
      const Eigen::Vector3d p_cam = T_cam_board * point;
      Eigen::Vector2d pixel;
      if (!camera.Project(p_cam, &pixel)) continue;
      if (!(pixel.x() >= -0.5 + border_px && pixel.x() < camera.width - 0.5 - border_px &&
            pixel.y() >= -0.5 + border_px && pixel.y() < camera.height - 0.5 - border_px)) {
        continue;
      }
      Eigen::Vector3d ray = Eigen::Vector3d::Zero();
      const double range = p_cam.norm();
      if (!camera.Unproject(pixel, &ray) || (ray - p_cam / range).norm() > 1e-6) continue;
      if (!(NearestRange(occluders, ray) < range)) {
        corners.push_back({boards[k].board->id(), corner_id, pixel});
      }
    }
  }
  return corners;
}

}  // namespace rigcal
