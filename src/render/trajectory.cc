#include "rigcal/render/trajectory.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "rigcal/geometry/rotation.h"
#include "rigcal/render/scene.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"
#include "rigcal/util/random.h"

namespace rigcal {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  return fields;
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Empty when `visibility` holds at rig pose T_world_rig; else what breaks it
// (boardless cameras checked first, then board cameras, each in list order).
std::string VisibilityViolation(const Scene& scene, const BoardVisibility& visibility,
                                const std::vector<BoardTexture>& board_textures,
                                const std::vector<BoardTexture>& plane_textures,
                                const Rigid3& T_world_rig) {
  const int num_cameras = static_cast<int>(scene.cameras.size());
  for (int c : visibility.boardless_cameras) {
    const std::vector<BoardView> views = BoardViews(scene, board_textures, c, T_world_rig);
    const std::vector<PlaneView> planes = PlaneViews(scene, plane_textures, c, T_world_rig);
    const std::vector<CornerTruth> corners = VisibleCorners(scene.cameras[c], views, planes, 0.0);
    if (!corners.empty()) {
      return "cam" + std::to_string(c) + " (boardless_cameras) sees " +
             std::to_string(corners.size()) + " corners of board " +
             std::to_string(corners.front().board_id);
    }
  }
  for (int c : visibility.BoardCameras(num_cameras)) {
    const std::vector<BoardView> views = BoardViews(scene, board_textures, c, T_world_rig);
    const std::vector<PlaneView> planes = PlaneViews(scene, plane_textures, c, T_world_rig);
    const std::vector<CornerTruth> corners = VisibleCorners(scene.cameras[c], views, planes, 2.0);
    double best = 0.0;
    for (size_t b = 0; b < scene.boards.size(); ++b) {
      int count = 0;
      for (const CornerTruth& corner : corners) count += corner.board_id == scene.boards[b].board.id();
      best = std::max(best, static_cast<double>(count) / scene.boards[b].board.NumCorners());
    }
    if (best < visibility.min_visible_fraction) {
      char buffer[160];
      std::snprintf(buffer, sizeof(buffer),
                    "cam%d sees at most %.1f%% of a board's corners (min_visible_fraction %.1f%%)",
                    c, 100.0 * best, 100.0 * visibility.min_visible_fraction);
      return buffer;
    }
  }
  return "";
}

// Checks the amplitudes and periods of a smooth trajectory's three axes.
void CheckAxes(const Eigen::Vector3d& amplitude, const Eigen::Vector3d& period,
               double max_amplitude, const std::string& amplitude_key,
               const std::string& period_key, const std::string& amplitude_range) {
  for (int i = 0; i < 3; ++i) {
    if (!(amplitude[i] >= 0.0 && amplitude[i] <= max_amplitude)) {
      throw InputError("", "trajectory." + amplitude_key + "[" + std::to_string(i) + "]",
                       "is " + std::to_string(amplitude[i]) + "; expected " + amplitude_range);
    }
    if (!(period[i] >= 2.0 && period[i] <= 1e9)) {
      throw InputError("", "trajectory." + period_key + "[" + std::to_string(i) + "]",
                       "is " + std::to_string(period[i]) + "; expected a period >= 2 frames");
    }
  }
}

void CheckRotationStep(double min_step, double max_step) {
  if (!(min_step >= 0.0 && min_step <= max_step && max_step <= kPi)) {
    if (min_step != 0.0 || max_step != 0.0) {
      throw InputError("", "trajectory.rotation_step",
                       "expected [min, max] with 0 <= min <= max <= pi radians");
    }
  }
}

// s(A, P, k) of SmoothOptions, for one axis.
double SmoothComponent(double amplitude, double period, double phase1, double phase2, int k) {
  static const double kGolden = 0.5 * (std::sqrt(5.0) - 1.0);
  return amplitude * (0.7 * std::sin(2.0 * kPi * k / period + phase1) +
                      0.3 * std::sin(2.0 * kPi * k / (kGolden * period) + phase2));
}

Trajectory MakeSmooth(const Scene& scene) {
  const SmoothOptions& s = scene.smooth;
  const std::vector<BoardTexture> board_textures = MakeBoardTextures(scene);
  const std::vector<BoardTexture> plane_textures = MakePlaneTextures(scene);
  const Eigen::Matrix3d R_nom = s.T_world_rig.RotationMatrix();
  const Eigen::Vector3d p_nom = s.T_world_rig.translation;
  std::string violation;
  for (int attempt = 0; attempt < s.max_attempts; ++attempt) {
    Random rng(MixSeed(scene.seed, 0x736dULL, static_cast<uint64_t>(attempt)));
    double phases[12];
    for (double& phase : phases) phase = 2.0 * kPi * rng.Uniform();
    Trajectory trajectory;
    violation.clear();
    for (int k = 0; k < s.num_frames && violation.empty(); ++k) {
      Eigen::Vector3d r, t;
      for (int i = 0; i < 3; ++i) {
        r[i] = SmoothComponent(s.rotation_amplitude[i], s.rotation_period[i], phases[i],
                               phases[6 + i], k);
        t[i] = SmoothComponent(s.translation_amplitude[i], s.translation_period[i], phases[3 + i],
                               phases[9 + i], k);
      }
      const Eigen::Matrix3d R_off = ExpSO3(r);
      const Rigid3 T_world_rig(
          R_nom * R_off,
          s.pivot + R_nom * R_off * R_nom.transpose() * (p_nom - s.pivot) + R_nom * t);
      const std::string where = "frame " + std::to_string(k) + ": ";
      if (k > 0 && s.HasRotationStep()) {
        const double step = RotationDistance(trajectory.T_world_rig.back(), T_world_rig);
        if (step < s.min_rotation_step || step > s.max_rotation_step) {
          char buffer[160];
          std::snprintf(
              buffer, sizeof(buffer),
              "rotation step %.4f rad from frame %d is outside rotation_step [%.4f, %.4f]", step,
              k - 1, s.min_rotation_step, s.max_rotation_step);
          violation = where + buffer;
          break;
        }
      }
      const std::string problem =
          VisibilityViolation(scene, s.visibility, board_textures, plane_textures, T_world_rig);
      if (!problem.empty()) violation = where + problem;
      trajectory.timestamps_ns.push_back(s.start_time_ns + k * s.frame_period_ns);
      trajectory.T_world_rig.push_back(T_world_rig);
    }
    if (violation.empty()) return trajectory;
  }
  throw InputError(
      scene.source, "trajectory",
      "no smooth trajectory meets the constraints in " + std::to_string(s.max_attempts) +
          " attempts (phases drawn from the seed); the last one fails at " + violation +
          "; lower the amplitudes, widen rotation_step, lower min_visible_fraction or "
          "raise max_attempts");
}

}  // namespace

void SweepOptions::Check() const {
  auto fail = [](const std::string& field, const std::string& problem) {
    throw InputError("", "trajectory." + field, problem);
  };
  if (num_frames < 1 || num_frames > 100000) fail("num_frames", "expected 1..100000 frames");
  if (start_time_ns < 0) fail("start_time_ns", "expected a timestamp >= 0");
  if (frame_period_ns <= 0) fail("frame_period_ns", "expected a period > 0 ns");
  if (!(max_tilt >= 0.0 && max_tilt <= 0.5 * kPi)) fail("max_tilt", "expected 0..pi/2 radians");
  if (!(max_roll >= 0.0 && max_roll <= kPi)) fail("max_roll", "expected 0..pi radians");
  if (!translation_jitter.allFinite() || (translation_jitter.array() < 0.0).any()) {
    fail("translation_jitter", "expected three half-ranges >= 0 metres");
  }
  if (!pivot.allFinite()) fail("pivot", "expected a finite point");
  CheckRotationStep(min_rotation_step, max_rotation_step);
  visibility.Check(-1);
  if (max_attempts_per_frame < 1) fail("max_attempts_per_frame", "expected >= 1");
}

void SmoothOptions::Check() const {
  auto fail = [](const std::string& field, const std::string& problem) {
    throw InputError("", "trajectory." + field, problem);
  };
  if (num_frames < 1 || num_frames > 100000) fail("num_frames", "expected 1..100000 frames");
  if (start_time_ns < 0) fail("start_time_ns", "expected a timestamp >= 0");
  if (frame_period_ns <= 0) fail("frame_period_ns", "expected a period > 0 ns");
  if (!pivot.allFinite()) fail("pivot", "expected a finite point");
  CheckAxes(rotation_amplitude, rotation_period, 0.5 * kPi, "rotation_amplitude", "rotation_period",
            "0..pi/2 radians");
  CheckAxes(translation_amplitude, translation_period, 1000.0, "translation_amplitude",
            "translation_period", "0..1000 metres");
  CheckRotationStep(min_rotation_step, max_rotation_step);
  visibility.Check(-1);
  if (max_attempts < 1 || max_attempts > 100000) fail("max_attempts", "expected 1..100000");
}

void BoardVisibility::Check(int num_cameras) const {
  if (!(min_visible_fraction > 0.0 && min_visible_fraction <= 1.0)) {
    throw InputError("", "trajectory.min_visible_fraction", "expected a fraction in (0, 1]");
  }
  auto check_list = [&](const std::vector<int>& list, const std::string& key) {
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string field = "trajectory." + key + "[" + std::to_string(i) + "]";
      if (list[i] < 0 || (num_cameras >= 0 && list[i] >= num_cameras)) {
        throw InputError(
            "", field,
            "is " + std::to_string(list[i]) + "; expected a camera index 0.." +
                (num_cameras >= 0 ? std::to_string(num_cameras - 1) : std::string("n-1")));
      }
      if (std::find(list.begin(), list.begin() + i, list[i]) != list.begin() + i) {
        throw InputError("", field, "camera " + std::to_string(list[i]) + " is listed twice");
      }
    }
  };
  check_list(board_cameras, "board_cameras");
  check_list(boardless_cameras, "boardless_cameras");
  for (size_t i = 0; i < boardless_cameras.size(); ++i) {
    if (std::find(board_cameras.begin(), board_cameras.end(), boardless_cameras[i]) !=
        board_cameras.end()) {
      throw InputError(
          "", "trajectory.boardless_cameras[" + std::to_string(i) + "]",
          "camera " + std::to_string(boardless_cameras[i]) + " is also in board_cameras");
    }
  }
}

std::vector<int> BoardVisibility::BoardCameras(int num_cameras) const {
  if (!board_cameras.empty()) return board_cameras;
  std::vector<int> cameras;
  for (int c = 0; c < num_cameras; ++c) {
    if (std::find(boardless_cameras.begin(), boardless_cameras.end(), c) ==
        boardless_cameras.end()) {
      cameras.push_back(c);
    }
  }
  return cameras;
}

Trajectory ParsePosesCsv(const std::string& text, const std::string& source) {
  Trajectory trajectory;
  std::stringstream stream(text);
  std::string line;
  int line_number = 0;
  while (std::getline(stream, line)) {
    ++line_number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::string where = "line " + std::to_string(line_number);
    const std::vector<std::string> fields = SplitCommas(trimmed);
    if (fields.size() != 8) {
      throw InputError(source, where,
                       "has " + std::to_string(fields.size()) +
                           " fields; expected timestamp_ns,tx,ty,tz,qx,qy,qz,qw");
    }
    double values[8];
    int64_t timestamp = 0;
    try {
      size_t used = 0;
      timestamp = std::stoll(Trim(fields[0]), &used);
      if (used != Trim(fields[0]).size() || timestamp < 0) throw std::invalid_argument("");
      for (int i = 1; i < 8; ++i) {
        const std::string f = Trim(fields[i]);
        values[i] = std::stod(f, &used);
        if (used != f.size() || !std::isfinite(values[i])) throw std::invalid_argument("");
      }
    } catch (const std::exception&) {
      throw InputError(source, where,
                       "expected an integer timestamp >= 0 (ns) and 7 finite numbers");
    }
    const Eigen::Quaterniond q(values[7], values[4], values[5], values[6]);
    if (std::abs(q.norm() - 1.0) > 1e-6) {
      throw InputError(source, where, "the quaternion (qx,qy,qz,qw) is not of unit norm");
    }
    if (!trajectory.timestamps_ns.empty() && timestamp <= trajectory.timestamps_ns.back()) {
      throw InputError(source, where, "timestamps must increase strictly");
    }
    trajectory.timestamps_ns.push_back(timestamp);
    trajectory.T_world_rig.emplace_back(q, Eigen::Vector3d(values[1], values[2], values[3]));
  }
  if (trajectory.timestamps_ns.empty()) throw InputError(source, "", "holds no poses");
  return trajectory;
}

Trajectory ReadPosesCsv(const std::string& path) { return ParsePosesCsv(ReadFileToString(path), path); }

std::string PosesCsvToString(const Trajectory& trajectory) {
  std::string out = "# timestamp_ns,tx,ty,tz,qx,qy,qz,qw  (T_world_rig, metres, unit quaternion)\n";
  char buffer[512];
  for (int i = 0; i < trajectory.NumFrames(); ++i) {
    const Rigid3& T = trajectory.T_world_rig[i];
    const Eigen::Quaterniond& q = T.rotation;
    std::snprintf(buffer, sizeof(buffer), "%" PRId64 ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  trajectory.timestamps_ns[i], T.translation.x(), T.translation.y(),
                  T.translation.z(), q.x(), q.y(), q.z(), q.w());
    out += buffer;
  }
  return out;
}

Trajectory MakeTrajectory(const Scene& scene) {
  if (scene.trajectory_type == TrajectoryType::kListed) return scene.listed;
  if (scene.trajectory_type == TrajectoryType::kSmooth) return MakeSmooth(scene);
  const SweepOptions& s = scene.sweep;
  const std::vector<BoardTexture> textures = MakeBoardTextures(scene);
  const std::vector<BoardTexture> plane_textures = MakePlaneTextures(scene);
  Random rng(MixSeed(scene.seed, 0x7261ULL));
  const Eigen::Matrix3d R_nom = s.T_world_rig.RotationMatrix();
  const Eigen::Vector3d p_nom = s.T_world_rig.translation;
  Trajectory trajectory;
  for (int k = 0; k < s.num_frames; ++k) {
    bool found = false;
    for (int attempt = 0; attempt < s.max_attempts_per_frame && !found; ++attempt) {
      const double tilt = s.max_tilt * std::sqrt(rng.Uniform());
      const double phi = 2.0 * kPi * rng.Uniform();
      const double roll = rng.Uniform(-s.max_roll, s.max_roll);
      const Eigen::Vector3d jitter(rng.Uniform(-1.0, 1.0) * s.translation_jitter.x(),
                                   rng.Uniform(-1.0, 1.0) * s.translation_jitter.y(),
                                   rng.Uniform(-1.0, 1.0) * s.translation_jitter.z());
      const Eigen::Matrix3d R_off = ExpSO3(Eigen::Vector3d(tilt * std::cos(phi), tilt * std::sin(phi), 0.0)) *
                                    ExpSO3(Eigen::Vector3d(0.0, 0.0, roll));
      const Eigen::Matrix3d R = R_nom * R_off;
      const Eigen::Vector3d p = s.pivot + R_nom * R_off * R_nom.transpose() * (p_nom - s.pivot) + R_nom * jitter;
      const Rigid3 T_world_rig(R, p);
      if (k > 0 && s.HasRotationStep()) {
        const double step = RotationDistance(trajectory.T_world_rig.back(), T_world_rig);
        if (step < s.min_rotation_step || step > s.max_rotation_step) continue;
      }
      if (!VisibilityViolation(scene, s.visibility, textures, plane_textures, T_world_rig)
               .empty()) {
        continue;
      }
      trajectory.timestamps_ns.push_back(s.start_time_ns + k * s.frame_period_ns);
      trajectory.T_world_rig.push_back(T_world_rig);
      found = true;
    }
    if (!found) {
      throw InputError(scene.source, "trajectory",
                       "no pose for frame " + std::to_string(k) + " passes the constraints after " +
                           std::to_string(s.max_attempts_per_frame) +
                           " attempts; widen max_tilt/max_roll/rotation_step, lower "
                           "min_visible_fraction or revise board_cameras/boardless_cameras");
    }
  }
  return trajectory;
}

}  // namespace rigcal
