#include "textured_room.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rigcal/util/random.h"

namespace rigcal::testing {
namespace {

constexpr double kDegree = M_PI / 180.0;

// Cache of unit rays (camera frame) for every sub-pixel sample of a camera.
struct RayTable {
  std::vector<double> params;
  int width = 0, height = 0, supersampling = 0;
  CameraModelId model = CameraModelId::kPinholeRadtan;
  std::vector<Eigen::Vector3f> rays;  // NaN where Unproject fails
};

const RayTable& Rays(const Camera& camera, int supersampling) {
  static RayTable table;
  if (table.params == camera.params && table.width == camera.width &&
      table.height == camera.height && table.supersampling == supersampling &&
      table.model == camera.model_id) {
    return table;
  }
  table.params = camera.params;
  table.width = camera.width;
  table.height = camera.height;
  table.supersampling = supersampling;
  table.model = camera.model_id;
  const int s = supersampling;
  table.rays.assign(static_cast<size_t>(camera.width) * camera.height * s * s,
                    Eigen::Vector3f::Constant(std::nanf("")));
  size_t k = 0;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      for (int a = 0; a < s; ++a) {
        for (int b = 0; b < s; ++b, ++k) {
          const Eigen::Vector2d pixel(u + (b + 0.5) / s - 0.5, v + (a + 0.5) / s - 0.5);
          Eigen::Vector3d ray;
          if (camera.Unproject(pixel, &ray)) table.rays[k] = ray.cast<float>();
        }
      }
    }
  }
  return table;
}

}  // namespace

cv::Mat MakeRichTexture(int width, int height, uint64_t seed) {
  Random rng(seed);
  cv::Mat texture = cv::Mat::zeros(height, width, CV_32F);
  for (int wavelength = 8; wavelength <= 256; wavelength *= 2) {
    const int gw = width / wavelength + 3;
    const int gh = height / wavelength + 3;
    cv::Mat grid(gh, gw, CV_32F);
    for (int y = 0; y < gh; ++y) {
      for (int x = 0; x < gw; ++x) grid.at<float>(y, x) = static_cast<float>(rng.Uniform(-1, 1));
    }
    cv::Mat octave;
    cv::resize(grid, octave, cv::Size(gw * wavelength, gh * wavelength), 0, 0, cv::INTER_CUBIC);
    const float amplitude = static_cast<float>(std::sqrt(wavelength / 256.0));
    texture += amplitude * octave(cv::Rect(wavelength, wavelength, width, height));
  }
  cv::Scalar mean, stddev;
  cv::meanStdDev(texture, mean, stddev);
  texture = (texture - mean[0]) * (35.0 / stddev[0]) + 128.0;
  const int shapes = width * height / 2500;
  for (int i = 0; i < shapes; ++i) {
    const double cx = rng.Uniform(0, width), cy = rng.Uniform(0, height);
    const double size = rng.Uniform(8, 60);
    const cv::Scalar grey(rng.Uniform(10, 245));
    const double kind = rng.Uniform();
    if (kind < 0.4) {
      const double angle = rng.Uniform(0, M_PI);
      const double aspect = rng.Uniform(0.3, 1.0);
      std::vector<cv::Point> corners;
      for (int c = 0; c < 4; ++c) {
        const double x = (c == 0 || c == 3 ? -0.5 : 0.5) * size;
        const double y = (c < 2 ? -0.5 : 0.5) * size * aspect;
        corners.emplace_back(static_cast<int>(cx + x * std::cos(angle) - y * std::sin(angle)),
                             static_cast<int>(cy + x * std::sin(angle) + y * std::cos(angle)));
      }
      cv::fillConvexPoly(texture, corners, grey);
    } else if (kind < 0.7) {
      std::vector<cv::Point> corners;
      for (int c = 0; c < 3; ++c) {
        const double angle = rng.Uniform(0, 2 * M_PI);
        corners.emplace_back(static_cast<int>(cx + 0.6 * size * std::cos(angle)),
                             static_cast<int>(cy + 0.6 * size * std::sin(angle)));
      }
      cv::fillConvexPoly(texture, corners, grey);
    } else {
      cv::circle(texture, cv::Point(static_cast<int>(cx), static_cast<int>(cy)),
                 static_cast<int>(0.4 * size), grey, cv::FILLED);
    }
  }
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 0.6);
  cv::min(cv::max(texture, 0.0), 255.0, texture);
  return texture;
}

TexturedRoom::TexturedRoom(const Eigen::Vector3d& min_corner, const Eigen::Vector3d& max_corner,
                           double texel_m, uint64_t seed)
    : min_(min_corner), max_(max_corner), texel_m_(texel_m) {
  const Eigen::Vector3d extent = max_ - min_;
  for (int axis = 0; axis < 3; ++axis) {
    const int j = (axis + 1) % 3, k = (axis + 2) % 3;
    const int cols = static_cast<int>(std::ceil(extent[j] / texel_m)) + 2;
    const int rows = static_cast<int>(std::ceil(extent[k] / texel_m)) + 2;
    for (int side = 0; side < 2; ++side) {
      textures_[2 * axis + side] = MakeRichTexture(cols, rows, seed * 131 + 2 * axis + side);
    }
  }
}

float TexturedRoom::Sample(const Eigen::Vector3f& origin, const Eigen::Vector3f& ray) const {
  float best = std::numeric_limits<float>::infinity();
  int wall = -1;
  for (int axis = 0; axis < 3; ++axis) {
    if (ray[axis] > 1e-9f) {
      const float t = (static_cast<float>(max_[axis]) - origin[axis]) / ray[axis];
      if (t < best) best = t, wall = 2 * axis + 1;
    } else if (ray[axis] < -1e-9f) {
      const float t = (static_cast<float>(min_[axis]) - origin[axis]) / ray[axis];
      if (t < best) best = t, wall = 2 * axis;
    }
  }
  if (wall < 0) return 0.0f;
  const int axis = wall / 2;
  const int j = (axis + 1) % 3, k = (axis + 2) % 3;
  const float inverse_texel = static_cast<float>(1.0 / texel_m_);
  const float u = (origin[j] + best * ray[j] - static_cast<float>(min_[j])) * inverse_texel;
  const float v = (origin[k] + best * ray[k] - static_cast<float>(min_[k])) * inverse_texel;
  const cv::Mat& texture = textures_[wall];
  const float uc = std::clamp(u, 0.0f, texture.cols - 1.001f);
  const float vc = std::clamp(v, 0.0f, texture.rows - 1.001f);
  const int u0 = static_cast<int>(uc), v0 = static_cast<int>(vc);
  const float fu = uc - u0, fv = vc - v0;
  const float* row0 = texture.ptr<float>(v0);
  const float* row1 = texture.ptr<float>(v0 + 1);
  return (1 - fv) * ((1 - fu) * row0[u0] + fu * row0[u0 + 1]) +
         fv * ((1 - fu) * row1[u0] + fu * row1[u0 + 1]);
}

cv::Mat TexturedRoom::Render(const Camera& camera, const Rigid3& world_from_cam,
                             const RenderOptions& options, uint64_t noise_seed) const {
  const int s = options.supersampling;
  const RayTable& table = Rays(camera, s);
  const Eigen::Matrix3f r = world_from_cam.RotationMatrix().cast<float>();
  const Eigen::Vector3f origin = world_from_cam.translation.cast<float>();
  cv::Mat image(camera.height, camera.width, CV_32F);
  size_t k = 0;
  for (int v = 0; v < camera.height; ++v) {
    float* row = image.ptr<float>(v);
    for (int u = 0; u < camera.width; ++u) {
      float sum = 0.0f;
      for (int i = 0; i < s * s; ++i, ++k) {
        const Eigen::Vector3f& ray = table.rays[k];
        if (ray.allFinite()) sum += Sample(origin, r * ray);
      }
      row[u] = sum / static_cast<float>(s * s);
    }
  }
  if (options.blur_sigma_px > 0.0) {
    cv::GaussianBlur(image, image, cv::Size(0, 0), options.blur_sigma_px);
  }
  Random rng(noise_seed);
  cv::Mat out(camera.height, camera.width, CV_8U);
  for (int v = 0; v < camera.height; ++v) {
    const float* in = image.ptr<float>(v);
    uchar* o = out.ptr<uchar>(v);
    for (int u = 0; u < camera.width; ++u) {
      const double value = in[u] + (options.noise_sigma > 0 ? rng.Normal(options.noise_sigma) : 0);
      o[u] = static_cast<uchar>(std::clamp(std::lround(value), 0L, 255L));
    }
  }
  return out;
}

double TexturedRoom::AxisDepth(const Rigid3& world_from_cam) const {
  return (Intersect(world_from_cam, Eigen::Vector3d::UnitZ()) - world_from_cam.translation).norm();
}

Eigen::Vector3d TexturedRoom::Intersect(const Rigid3& world_from_cam,
                                        const Eigen::Vector3d& ray_in_cam) const {
  const Eigen::Vector3d ray = world_from_cam.rotation * ray_in_cam.normalized();
  const Eigen::Vector3d& o = world_from_cam.translation;
  double best = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    if (ray[axis] > 1e-12) best = std::min(best, (max_[axis] - o[axis]) / ray[axis]);
    if (ray[axis] < -1e-12) best = std::min(best, (min_[axis] - o[axis]) / ray[axis]);
  }
  return o + best * ray;
}

std::vector<Rigid3> SmoothTrajectory(int frames, double amplitude_scale,
                                     double translation_scale) {
  std::vector<Rigid3> poses;
  for (int i = 0; i < frames; ++i) {
    const double t = i;
    const double yaw = amplitude_scale * 35.0 * kDegree * std::sin(2 * M_PI * t / 90.0);
    const double pitch = amplitude_scale * 18.0 * kDegree * std::sin(2 * M_PI * t / 60.0 + 0.5);
    const double roll = amplitude_scale * 8.0 * kDegree * std::sin(2 * M_PI * t / 75.0 + 1.0);
    const Eigen::Matrix3d rotation =
        (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
            .toRotationMatrix();
    const Eigen::Vector3d centre =
        translation_scale * Eigen::Vector3d(0.12 * std::sin(2 * M_PI * t / 70.0),
                                            0.06 * std::sin(2 * M_PI * t / 50.0 + 1.0),
                                            0.10 * std::sin(2 * M_PI * t / 80.0 + 2.0));
    poses.emplace_back(rotation, centre);
  }
  return poses;
}

TexturedRoom MakeTestRoom(uint64_t seed) {
  return TexturedRoom(Eigen::Vector3d(-2.0, -1.4, -2.5), Eigen::Vector3d(2.2, 1.5, 3.2), 0.003,
                      seed);
}

void WriteSequence(const TexturedRoom& room, const Camera& camera, const std::vector<Rigid3>& poses,
                   const std::string& dir, const RenderOptions& options, uint64_t noise_seed,
                   std::vector<std::string>* ids, std::vector<std::string>* paths) {
  std::filesystem::create_directories(dir);
  ids->clear();
  paths->clear();
  for (size_t i = 0; i < poses.size(); ++i) {
    char id[32];
    std::snprintf(id, sizeof(id), "%04zu", i);
    const std::string path = dir + "/frame_" + id + ".png";
    cv::imwrite(path, room.Render(camera, poses[i], options, noise_seed * 1000003 + i),
                {cv::IMWRITE_PNG_COMPRESSION, 1});
    ids->push_back(id);
    paths->push_back(path);
  }
}

Camera EurocCamera(bool with_distortion) {
  Camera camera;
  camera.model_id = CameraModelId::kPinholeRadtan;
  camera.width = 752;
  camera.height = 480;
  camera.params = {458.654, 457.296, 367.215, 248.375, 0.0, 0.0, 0.0, 0.0};
  if (with_distortion) {
    camera.params[4] = -0.28340811;
    camera.params[5] = 0.07395907;
    camera.params[6] = 0.00019359;
    camera.params[7] = 1.76187114e-05;
  }
  return camera;
}

}  // namespace rigcal::testing
