#include "rigcal/render/trajectory.h"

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

// Fraction of `board`'s corners each camera sees, maximised over boards,
// minimised over cameras.
double WorstCameraVisibility(const Scene& scene, const std::vector<BoardTexture>& textures,
                             const Rigid3& T_world_rig) {
  double worst = 1.0;
  for (size_t c = 0; c < scene.cameras.size(); ++c) {
    const Rigid3 T_cam_world = scene.T_cam_rig[c] * T_world_rig.Inverse();
    std::vector<BoardView> views;
    for (size_t b = 0; b < scene.boards.size(); ++b) {
      views.push_back({&scene.boards[b].board, &textures[b], T_cam_world * scene.boards[b].T_world_board});
    }
    const std::vector<CornerTruth> corners = VisibleCorners(scene.cameras[c], views, 2.0);
    double best = 0.0;
    for (size_t b = 0; b < scene.boards.size(); ++b) {
      int count = 0;
      for (const CornerTruth& corner : corners) count += corner.board_id == scene.boards[b].board.id();
      best = std::max(best, static_cast<double>(count) / scene.boards[b].board.NumCorners());
    }
    worst = std::min(worst, best);
  }
  return worst;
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
  if (!(min_rotation_step >= 0.0 && min_rotation_step <= max_rotation_step &&
        max_rotation_step <= kPi)) {
    if (min_rotation_step != 0.0 || max_rotation_step != 0.0) {
      fail("rotation_step", "expected [min, max] with 0 <= min <= max <= pi radians");
    }
  }
  if (!(min_visible_fraction > 0.0 && min_visible_fraction <= 1.0)) {
    fail("min_visible_fraction", "expected a fraction in (0, 1]");
  }
  if (max_attempts_per_frame < 1) fail("max_attempts_per_frame", "expected >= 1");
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
  const SweepOptions& s = scene.sweep;
  std::vector<BoardTexture> textures;
  for (const SceneBoard& b : scene.boards) textures.push_back(MakeBoardTexture(b.board, b.texture));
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
      if (WorstCameraVisibility(scene, textures, T_world_rig) < s.min_visible_fraction) continue;
      trajectory.timestamps_ns.push_back(s.start_time_ns + k * s.frame_period_ns);
      trajectory.T_world_rig.push_back(T_world_rig);
      found = true;
    }
    if (!found) {
      throw InputError(scene.source, "trajectory",
                       "no pose for frame " + std::to_string(k) + " passes the constraints after " +
                           std::to_string(s.max_attempts_per_frame) +
                           " attempts; widen max_tilt/max_roll/rotation_step or lower "
                           "min_visible_fraction");
    }
  }
  return trajectory;
}

}  // namespace rigcal
