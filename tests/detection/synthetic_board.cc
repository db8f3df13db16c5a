#include "synthetic_board.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <apriltag/tag36h11.h>
#include <opencv2/imgproc.hpp>

namespace rigcal::testing {
namespace {

// 0 = black, 1 = white, -1 = off the board.
struct Pattern {
  const Board& board;
  int border_bits;
  std::vector<uint64_t> codes;
  std::vector<int> bit_x, bit_y;  // 0..5 data cells, printed orientation
  double margin;

  Pattern(const Board& b, int border) : board(b), border_bits(border) {
    apriltag_family_t* f = tag36h11_create();
    codes.assign(f->codes, f->codes + f->ncodes);
    for (uint32_t i = 0; i < f->nbits; ++i) {
      bit_x.push_back(static_cast<int>(f->bit_x[i]) - 1);
      bit_y.push_back(static_cast<int>(f->bit_y[i]) - 1);
    }
    tag36h11_destroy(f);
    if (board.IsAprilGrid()) {
      margin = board.aprilgrid().tag_size * 0.8;
    } else {
      margin = 1.5 * std::max(board.checkerboard().col_spacing, board.checkerboard().row_spacing);
    }
  }

  int operator()(double x, double y) const {
    const Eigen::Vector2d size = board.Size();
    if (board.IsCheckerboard()) {
      const auto& c = board.checkerboard();
      const double lo_x = -c.col_spacing, hi_x = size.x() + c.col_spacing;
      const double lo_y = -c.row_spacing, hi_y = size.y() + c.row_spacing;
      if (x < lo_x - margin || x > hi_x + margin || y < lo_y - margin || y > hi_y + margin) return -1;
      if (x < lo_x || x > hi_x || y < lo_y || y > hi_y) return 1;
      const int i = static_cast<int>(std::floor(x / c.col_spacing)) + 1;
      const int j = static_cast<int>(std::floor(y / c.row_spacing)) + 1;
      return (i + j) % 2 == 0 ? 0 : 1;  // the square outside corner 0 is black
    }
    const auto& p = board.aprilgrid();
    const double s = p.tag_size, g = p.tag_spacing * s, pitch = s + g;
    if (x < -g - margin || y < -g - margin || x > size.x() + g + margin || y > size.y() + g + margin)
      return -1;
    const int col = static_cast<int>(std::floor(x / pitch));
    const int row = static_cast<int>(std::floor(y / pitch));
    const double fx = x - col * pitch, fy = y - row * pitch;
    if (col >= 0 && row >= 0 && col < p.tag_cols && row < p.tag_rows && fx < s && fy < s) {
      const int w = 6 + 2 * border_bits;
      const int ci = std::min(w - 1, static_cast<int>(fx / s * w));
      const int cj = std::min(w - 1, static_cast<int>((s - fy) / s * w));  // printed row, from the top
      if (std::min({ci, cj, w - 1 - ci, w - 1 - cj}) < border_bits) return 0;
      const uint64_t code = codes[p.tag_id_offset + row * p.tag_cols + col];
      for (size_t b = 0; b < bit_x.size(); ++b) {
        if (bit_x[b] + border_bits == ci && bit_y[b] + border_bits == cj) {
          return (code >> (bit_x.size() - 1 - b)) & 1 ? 1 : 0;
        }
      }
      return 0;
    }
    if (border_bits == 2) {
      // Corner squares: [i*pitch - g, i*pitch] x [j*pitch - g, j*pitch].
      const double cx = x - std::floor((x + g) / pitch) * pitch;  // in [-g, s)
      const double cy = y - std::floor((y + g) / pitch) * pitch;
      const int i = static_cast<int>(std::floor((x + g) / pitch));
      const int j = static_cast<int>(std::floor((y + g) / pitch));
      if (cx < 0 && cy < 0 && i >= 0 && j >= 0 && i <= p.tag_cols && j <= p.tag_rows) return 0;
    }
    return 1;
  }
};

}  // namespace

void LookAtBoard(const Board& board, double distance, double tilt_deg, double tilt_axis_deg,
                 double roll_deg, SyntheticView* view) {
  const double d2r = M_PI / 180.0;
  // Board front facing the camera: x right, y up in the image, z towards the camera.
  Eigen::Matrix3d base;
  base << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  const Eigen::Vector3d axis(std::cos(tilt_axis_deg * d2r), std::sin(tilt_axis_deg * d2r), 0.0);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(roll_deg * d2r, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                            base * Eigen::AngleAxisd(tilt_deg * d2r, axis).toRotationMatrix();
  const Eigen::Vector2d size = board.Size();
  const Eigen::Vector3d centre(size.x() / 2, size.y() / 2, 0);
  view->R_cam_board = r;
  view->t_cam_board = Eigen::Vector3d(0, 0, distance) - r * centre;
}

SyntheticImage RenderBoard(const Board& board, const SyntheticView& v) {
  const Pattern pattern(board, v.border_bits);
  const double cx = (v.width - 1) / 2.0, cy = (v.height - 1) / 2.0;
  // Homography board (x, y, 1) -> image.
  Eigen::Matrix3d k;
  k << v.focal_px, 0, cx, 0, v.focal_px, cy, 0, 0, 1;
  Eigen::Matrix3d m;
  m.col(0) = v.R_cam_board.col(0);
  m.col(1) = v.R_cam_board.col(1);
  m.col(2) = v.t_cam_board;
  const Eigen::Matrix3d h = k * m;
  const Eigen::Matrix3d hinv = h.inverse();
  cv::Mat img(v.height, v.width, CV_32F);
  const int ss = v.supersampling;
  for (int row = 0; row < v.height; ++row) {
    float* out = img.ptr<float>(row);
    for (int col = 0; col < v.width; ++col) {
      double sum = 0.0;
      for (int a = 0; a < ss; ++a) {
        for (int b = 0; b < ss; ++b) {
          const double u = col + (b + 0.5) / ss - 0.5, w = row + (a + 0.5) / ss - 0.5;
          const Eigen::Vector3d q = hinv * Eigen::Vector3d(u, w, 1.0);
          int value = -1;
          if (q.z() * (hinv.row(2).dot(Eigen::Vector3d(cx, cy, 1.0))) > 0) {
            value = pattern(q.x() / q.z(), q.y() / q.z());
          }
          sum += value < 0 ? v.background : (value ? v.white : v.black);
        }
      }
      out[col] = static_cast<float>(sum / (ss * ss));
    }
  }
  if (v.blur_sigma_px > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), v.blur_sigma_px);
  SyntheticImage result;
  if (v.noise_sigma > 0) {
    std::mt19937 rng(v.seed);
    std::normal_distribution<float> noise(0.0f, static_cast<float>(v.noise_sigma));
    for (int row = 0; row < v.height; ++row) {
      float* p = img.ptr<float>(row);
      for (int col = 0; col < v.width; ++col) p[col] += noise(rng);
    }
  }
  img.convertTo(result.gray, CV_8U);  // rounds and saturates
  for (const auto& [id, point] : board.corners()) {
    const Eigen::Vector3d pc = v.R_cam_board * point + v.t_cam_board;
    if (pc.z() <= 0) continue;
    result.corners[id] = Eigen::Vector2d(v.focal_px * pc.x() / pc.z() + cx, v.focal_px * pc.y() / pc.z() + cy);
  }
  return result;
}

std::vector<int> FullyVisibleTags(const Board& board, const SyntheticImage& image, double margin,
                                  int width, int height) {
  std::vector<int> tags;
  if (!board.IsAprilGrid()) return tags;
  for (int id = board.FirstTagId(); id <= board.LastTagId(); ++id) {
    bool visible = true;
    for (int c : board.TagCornerIds(id)) {
      auto it = image.corners.find(c);
      visible = visible && it != image.corners.end() && it->second.x() >= margin &&
                it->second.y() >= margin && it->second.x() <= width - 1 - margin &&
                it->second.y() <= height - 1 - margin;
    }
    if (visible) tags.push_back(id);
  }
  return tags;
}

}  // namespace rigcal::testing
