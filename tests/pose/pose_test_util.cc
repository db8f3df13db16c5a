#include "pose_test_util.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rigcal/geometry/rotation.h"
#include "rigcal/io/dataset.h"

namespace rigcal::testing {

Rigid3 RandomViewOfBoard(const Board& board, Random& rng, double distance, double max_tilt) {
  const Eigen::Vector2d size = board.Size();
  const Eigen::Vector3d centre(0.5 * size.x(), 0.5 * size.y(), 0.0);
  // Viewing direction (from the board to the camera) within max_tilt of +z.
  const double tilt = max_tilt * std::sqrt(rng.Uniform());
  const double azimuth = rng.Uniform(0.0, 2.0 * M_PI);
  const Eigen::Vector3d dir(std::sin(tilt) * std::cos(azimuth),
                            std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
  const double d = distance * rng.Uniform(0.8, 1.2);
  const Eigen::Vector3d position = centre + d * dir;
  const Eigen::Vector3d target =
      centre + Eigen::Vector3d(rng.Uniform(-0.15, 0.15) * size.x(),
                               rng.Uniform(-0.15, 0.15) * size.y(), 0.0);
  const Eigen::Vector3d z = (target - position).normalized();
  Eigen::Vector3d up(std::cos(rng.Uniform(0.0, 2.0 * M_PI)), 0.0, 0.0);
  up.y() = std::sqrt(std::max(0.0, 1.0 - up.x() * up.x())) * (rng.Uniform() < 0.5 ? 1 : -1);
  const Eigen::Vector3d x = up.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r_board_cam;
  r_board_cam << x, y, z;
  return Rigid3(r_board_cam, position).Inverse();
}

BoardObservation ProjectBoard(const Camera& camera, const Board& board, const Rigid3& T_cam_board,
                              double sigma_px, Random& rng) {
  BoardObservation observation;
  observation.board_id = board.id();
  for (const auto& [id, point] : board.corners()) {
    const Eigen::Vector3d p = T_cam_board * point;
    Eigen::Vector2d pixel;
    if (!camera.Project(p, &pixel)) continue;
    if (pixel.x() < 1.0 || pixel.y() < 1.0 || pixel.x() > camera.width - 2.0 ||
        pixel.y() > camera.height - 2.0) {
      continue;
    }
    // Radtan folds over far outside its field of view: keep only invertible corners.
    Eigen::Vector2d normalized;
    if (!camera.UnprojectToNormalized(pixel, &normalized) ||
        (normalized - p.head<2>() / p.z()).norm() > 1e-6) {
      continue;
    }
    CornerObservation corner;
    corner.corner_id = id;
    corner.point_in_board = point;
    corner.pixel = pixel + Eigen::Vector2d(rng.Normal(sigma_px), rng.Normal(sigma_px));
    corner.sigma_px = sigma_px > 0.0 ? sigma_px : 0.1;
    observation.corners.push_back(corner);
  }
  return observation;
}

Rigid3 RandomVisibleView(const Camera& camera, const Board& board, Random& rng, double distance,
                         double max_tilt, int min_corners) {
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const Rigid3 T = RandomViewOfBoard(board, rng, distance, max_tilt);
    Random dummy(1);
    if (ProjectBoard(camera, board, T, 0.0, dummy).NumCorners() >= min_corners) return T;
  }
  return RandomViewOfBoard(board, rng, distance, max_tilt);
}

BoardObservation MirrorCheckerboard(const Board& board, const BoardObservation& observation) {
  BoardObservation mirrored = observation;
  for (CornerObservation& corner : mirrored.corners) {
    const int row = corner.corner_id / board.Cols();
    const int col = corner.corner_id % board.Cols();
    corner.corner_id = board.CheckerboardCornerId(board.Rows() - 1 - row, col);
    corner.point_in_board = board.CornerPoint(corner.corner_id);
  }
  std::sort(mirrored.corners.begin(), mirrored.corners.end(),
            [](const CornerObservation& a, const CornerObservation& b) {
              return a.corner_id < b.corner_id;
            });
  return mirrored;
}

CameraObservations ReadEurocAprilCsvFolder(const std::string& dir, const std::string& name,
                                           int width, int height) {
  CameraObservations camera;
  camera.camera_name = name;
  camera.width = width;
  camera.height = height;
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".csv") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end(), NaturalLess);
  for (const std::string& file : files) {
    std::ifstream in(file);
    std::string line;
    FrameObservations frame;
    frame.frame_id = std::filesystem::path(file).stem().string();
    BoardObservation board;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream s(line);
      std::string ts;
      double rows, cols, size, spacing, u, v, x, y, z;
      int tag_id, corner_idx;
      s >> ts >> rows >> cols >> size >> spacing >> u >> v >> x >> y >> z >> tag_id >> corner_idx;
      CornerObservation corner;
      corner.corner_id = 4 * tag_id + corner_idx;
      corner.pixel = Eigen::Vector2d(u, v);
      corner.point_in_board = Eigen::Vector3d(x, y, z);
      board.corners.push_back(corner);
    }
    std::sort(board.corners.begin(), board.corners.end(),
              [](const CornerObservation& a, const CornerObservation& b) {
                return a.corner_id < b.corner_id;
              });
    frame.result.status = board.corners.empty() ? DetectionStatus::kNoBoard : DetectionStatus::kOk;
    if (!board.corners.empty()) frame.result.boards.push_back(board);
    camera.frames.push_back(frame);
  }
  return camera;
}

std::string SharedDataDir() {
  const std::string dir = RIGCAL_SHARED_DATA_DIR;
  return std::filesystem::is_directory(dir) ? dir : "";
}

}  // namespace rigcal::testing
