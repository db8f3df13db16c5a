#include "rigcal/render/scene.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <filesystem>
#include <set>

#include <yaml-cpp/yaml.h>

#include "rigcal/geometry/rotation.h"
#include "rigcal/io/target_yaml.h"
#include "rigcal/io/yaml_reader.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

using yaml::LineOf;
using yaml::StrictMap;

// Rethrows an InputError with `file` (and a field prefix) when it has none.
template <typename Fn>
auto WithContext(const std::string& file, const std::string& prefix, Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    const std::string field = e.field().empty() ? prefix
                              : prefix.empty()  ? e.field()
                                                : prefix + "." + e.field();
    throw InputError(file, field, e.problem());
  }
}

Rigid3 ReadPose(const YAML::Node& node, const std::string& source, const std::string& field) {
  StrictMap pose(node, source, field, {"rotation", "translation"});
  const std::vector<double> r = pose.List("rotation", 3);
  const std::vector<double> t = pose.List("translation", 3);
  return Rigid3(ExpSO3(Eigen::Vector3d(r[0], r[1], r[2])), Eigen::Vector3d(t[0], t[1], t[2]));
}

std::string Resolve(const std::string& base_dir, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || base_dir.empty()) return p.string();
  return (std::filesystem::path(base_dir) / p).string();
}

void ReadCameras(const StrictMap& top, const std::string& source, const std::string& base_dir,
                 Scene* scene) {
  const YAML::Node node = top.Get("camchain");
  std::string file = source;
  if (node.IsScalar()) {
    file = Resolve(base_dir, node.Scalar());
    scene->camchain = ReadCamchainYaml(file);
  } else {
    YAML::Emitter emitter;
    emitter << node;
    scene->camchain = WithContext(source, "camchain",
                                  [&] { return ParseCamchainYaml(emitter.c_str(), source); });
  }
  Rigid3 T_cam_rig;
  for (size_t n = 0; n < scene->camchain.cameras.size(); ++n) {
    const CamchainCamera& cc = scene->camchain.cameras[n];
    const std::string cam = "cam" + std::to_string(n);
    const Camera camera = WithContext(file, cam, [&] { return ToCamera(cc.intrinsics, file); });
    if (n > 0) {
      if (!cc.T_cn_cnm1) {
        throw InputError(file, cam + ".T_cn_cnm1",
                         "missing; rendering needs every camera's pose on the rig");
      }
      T_cam_rig = *cc.T_cn_cnm1 * T_cam_rig;
    }
    scene->cameras.push_back(camera);
    scene->T_cam_rig.push_back(T_cam_rig);
  }
}

void ReadTargets(const StrictMap& top, const std::string& source, const std::string& base_dir,
                 Scene* scene) {
  const YAML::Node node = top.Get("target");
  if (node.IsScalar()) {
    scene->targets = ReadTargetYaml(Resolve(base_dir, node.Scalar()));
  } else {
    YAML::Emitter emitter;
    emitter << node;
    scene->targets =
        WithContext(source, "target", [&] { return ParseTargetYaml(emitter.c_str(), source); });
  }
  const YAML::Node boards = top.Get("boards");
  if (!boards.IsSequence()) {
    throw InputError(source, "boards", "expected a list with one entry per board" + LineOf(boards));
  }
  std::map<int, SceneBoard> by_id;
  for (size_t i = 0; i < boards.size(); ++i) {
    const std::string field = "boards[" + std::to_string(i) + "]";
    StrictMap entry(boards[i], source, field,
                    {"id", "T_world_board", "flavour", "margin", "copies", "moved"});
    const int id = static_cast<int>(entry.Int("id", 0, true));
    const Board* board = scene->targets.FindBoardById(id);
    if (!board) {
      throw InputError(source, field + ".id",
                       "is " + std::to_string(id) + "; the target has no board with this id");
    }
    if (by_id.count(id)) throw InputError(source, field + ".id", "board " + std::to_string(id) + " given twice");
    SceneBoard sb{*board, {}, ReadPose(entry.Get("T_world_board"), source, field + ".T_world_board"),
                  {}, -1, Rigid3()};
    if (board->IsAprilGrid() && board->aprilgrid().tag_border_bits == 1) {
      sb.texture.flavour = BoardFlavour::kAprilTag;  // the target's 1-bit border
    }
    if (entry.Has("flavour")) {
      const std::string flavour = entry.String("flavour");
      if (flavour == "kalibr") {
        sb.texture.flavour = BoardFlavour::kKalibr;
      } else if (flavour == "apriltag") {
        sb.texture.flavour = BoardFlavour::kAprilTag;
      } else {
        throw InputError(source, field + ".flavour",
                         "is '" + flavour + "'; expected kalibr or apriltag");
      }
      if (!board->IsAprilGrid()) {
        throw InputError(source, field + ".flavour", "applies to AprilGrids only");
      }
      if (flavour == "kalibr" && board->aprilgrid().tag_border_bits == 1) {
        throw InputError(source, field + ".flavour",
                         "is kalibr (2-bit tag border) but the target's tagBorderBits is 1; use "
                         "apriltag");
      }
      if (flavour == "apriltag" && board->aprilgrid().tag_border_bits != 1) {
        // The dataset's target.yaml must describe the printed 1-bit border.
        AprilGridParams params = board->aprilgrid();
        params.tag_border_bits = 1;
        sb.board = MakeAprilGrid(params, board->id());
      }
    }
    if (entry.Has("copies")) {
      const YAML::Node copies = entry.Get("copies");
      if (!copies.IsSequence()) {
        throw InputError(source, field + ".copies", "expected a list of poses" + LineOf(copies));
      }
      for (size_t k = 0; k < copies.size(); ++k) {
        sb.copies.push_back(
            ReadPose(copies[k], source, field + ".copies[" + std::to_string(k) + "]"));
      }
    }
    if (entry.Has("moved")) {
      StrictMap moved(entry.Get("moved"), source, field + ".moved", {"from_frame", "T_world_board"});
      sb.moved_from_frame = static_cast<int>(moved.Int("from_frame", 0, true));
      if (sb.moved_from_frame < 0) {
        throw InputError(source, field + ".moved.from_frame", "expected a frame index >= 0");
      }
      sb.T_world_board_moved =
          ReadPose(moved.Get("T_world_board"), source, field + ".moved.T_world_board");
    }
    sb.texture.margin = entry.Double("margin", -1.0);
    if (entry.Has("margin") && sb.texture.margin < 0.0) {
      throw InputError(source, field + ".margin", "expected a margin >= 0 metres");
    }
    by_id.emplace(id, sb);
  }
  for (const Board& board : scene->targets.boards()) {
    auto it = by_id.find(board.id());
    if (it == by_id.end()) {
      throw InputError(source, "boards",
                       "board " + std::to_string(board.id()) + " of the target has no entry (pose)");
    }
    scene->boards.push_back(it->second);
  }
  std::vector<Board> printed;  // the target as rendered (tagBorderBits from the flavour)
  for (const SceneBoard& sb : scene->boards) printed.push_back(sb.board);
  scene->targets = TargetSet(printed);
}

void ReadPlanes(const StrictMap& top, const std::string& source, Scene* scene) {
  if (!top.Has("planes")) return;
  const YAML::Node planes = top.Get("planes");
  if (!planes.IsSequence()) {
    throw InputError(source, "planes", "expected a list of planes" + LineOf(planes));
  }
  std::set<int> ids;
  for (size_t i = 0; i < planes.size(); ++i) {
    const std::string field = "planes[" + std::to_string(i) + "]";
    StrictMap entry(planes[i], source, field, {"id", "T_world_plane", "size", "texture"});
    ScenePlane plane;
    const int64_t id = entry.Int("id", 0, true);
    if (id < 0 || id > 1000000)
      throw InputError(source, field + ".id", "expected an integer 0..1000000");
    plane.id = static_cast<int>(id);
    if (!ids.insert(plane.id).second) {
      throw InputError(source, field + ".id", "plane " + std::to_string(id) + " given twice");
    }
    plane.T_world_plane = ReadPose(entry.Get("T_world_plane"), source, field + ".T_world_plane");
    const std::vector<double> size = entry.List("size", 2);
    for (int k = 0; k < 2; ++k) {
      if (!(size[k] > 0.0 && size[k] <= 1000.0)) {
        throw InputError(
            source, field + ".size[" + std::to_string(k) + "]",
            "is " + std::to_string(size[k]) + "; expected a length in (0, 1000] metres");
      }
    }
    plane.size = Eigen::Vector2d(size[0], size[1]);
    plane.texture.seed = MixSeed(scene->seed, 0x706c616eULL, static_cast<uint64_t>(plane.id));
    if (entry.Has("texture")) {
      StrictMap texture(entry.Get("texture"), source, field + ".texture",
                        {"seed", "cell_size", "levels", "split_probability"});
      PlaneTextureOptions& t = plane.texture;
      if (texture.Has("seed")) {
        const int64_t seed = texture.Int("seed", 0);
        if (seed < 0) throw InputError(source, field + ".texture.seed", "expected an integer >= 0");
        t.seed = static_cast<uint64_t>(seed);
      }
      t.cell_size = texture.Double("cell_size", t.cell_size);
      t.levels = static_cast<int>(std::clamp<int64_t>(texture.Int("levels", t.levels), -1, 1000));
      t.split_probability = texture.Double("split_probability", t.split_probability);
    }
    scene->planes.push_back(plane);
  }
}

BoardVisibility ReadVisibility(const StrictMap& t, const BoardVisibility& defaults) {
  BoardVisibility v = defaults;
  v.min_visible_fraction = t.Double("min_visible_fraction", v.min_visible_fraction);
  v.board_cameras = t.IntList("board_cameras");
  v.boardless_cameras = t.IntList("boardless_cameras");
  return v;
}

void ReadSmooth(const YAML::Node& node, const std::string& source, Scene* scene) {
  StrictMap t(node, source, "trajectory",
              {"type", "num_frames", "start_time_ns", "frame_period_ns", "T_world_rig", "pivot",
               "rotation_amplitude", "rotation_period", "translation_amplitude",
               "translation_period", "rotation_step", "min_visible_fraction", "board_cameras",
               "boardless_cameras", "max_attempts"});
  SmoothOptions& s = scene->smooth;
  scene->trajectory_type = TrajectoryType::kSmooth;
  s.num_frames =
      static_cast<int>(std::clamp<int64_t>(t.Int("num_frames", s.num_frames, true), -1, 1000000));
  s.start_time_ns = t.Int("start_time_ns", s.start_time_ns);
  s.frame_period_ns = t.Int("frame_period_ns", s.frame_period_ns);
  if (t.Has("T_world_rig"))
    s.T_world_rig = ReadPose(t.Get("T_world_rig"), source, "trajectory.T_world_rig");
  s.pivot = t.Vector3("pivot", s.T_world_rig.translation);
  s.rotation_amplitude = t.Vector3("rotation_amplitude", s.rotation_amplitude);
  s.rotation_period = t.Vector3("rotation_period", s.rotation_period);
  s.translation_amplitude = t.Vector3("translation_amplitude", s.translation_amplitude);
  s.translation_period = t.Vector3("translation_period", s.translation_period);
  if (t.Has("rotation_step")) {
    const std::vector<double> step = t.List("rotation_step", 2);
    s.min_rotation_step = step[0];
    s.max_rotation_step = step[1];
  }
  s.visibility = ReadVisibility(t, s.visibility);
  s.max_attempts =
      static_cast<int>(std::clamp<int64_t>(t.Int("max_attempts", s.max_attempts), -1, 1000000));
  WithContext(source, "", [&] {
    s.Check();
    s.visibility.Check(static_cast<int>(scene->cameras.size()));
    return 0;
  });
}

void ReadTrajectory(const StrictMap& top, const std::string& source, const std::string& base_dir,
                    Scene* scene) {
  const YAML::Node node = top.Get("trajectory");
  if (!node.IsMap() || !node["type"]) {
    throw InputError(source, "trajectory.type", "missing; expected listed, sweep or smooth" + LineOf(node));
  }
  const std::string type = node["type"].IsScalar() ? node["type"].Scalar() : "";
  if (type == "listed") {
    StrictMap t(node, source, "trajectory", {"type", "poses"});
    scene->trajectory_type = TrajectoryType::kListed;
    scene->listed = ReadPosesCsv(Resolve(base_dir, t.String("poses")));
    return;
  }
  if (type == "smooth") {
    ReadSmooth(node, source, scene);
    return;
  }
  if (type != "sweep") {
    throw InputError(source, "trajectory.type",
                     "is '" + type + "'; expected listed, sweep or smooth");
  }
  StrictMap t(
      node, source, "trajectory",
      {"type", "num_frames", "start_time_ns", "frame_period_ns", "T_world_rig", "pivot", "max_tilt",
       "max_roll", "translation_jitter", "rotation_step", "min_visible_fraction", "board_cameras",
       "boardless_cameras", "max_attempts_per_frame"});
  SweepOptions& s = scene->sweep;
  scene->trajectory_type = TrajectoryType::kSweep;
  s.num_frames = static_cast<int>(t.Int("num_frames", s.num_frames, true));
  s.start_time_ns = t.Int("start_time_ns", s.start_time_ns);
  s.frame_period_ns = t.Int("frame_period_ns", s.frame_period_ns);
  if (t.Has("T_world_rig")) s.T_world_rig = ReadPose(t.Get("T_world_rig"), source, "trajectory.T_world_rig");
  s.pivot = t.Vector3("pivot", s.T_world_rig.translation);
  s.max_tilt = t.Double("max_tilt", s.max_tilt);
  s.max_roll = t.Double("max_roll", s.max_roll);
  s.translation_jitter = t.Vector3("translation_jitter", s.translation_jitter);
  if (t.Has("rotation_step")) {
    const std::vector<double> step = t.List("rotation_step", 2);
    s.min_rotation_step = step[0];
    s.max_rotation_step = step[1];
  }
  s.visibility = ReadVisibility(t, s.visibility);
  s.max_attempts_per_frame =
      static_cast<int>(t.Int("max_attempts_per_frame", s.max_attempts_per_frame));
  WithContext(source, "", [&] {
    s.Check();
    s.visibility.Check(static_cast<int>(scene->cameras.size()));
    return 0;
  });
}

void ReadImage(const StrictMap& top, const std::string& source, Scene* scene) {
  if (!top.Has("image")) return;
  StrictMap image(top.Get("image"), source, "image",
                  {"blur_sigma", "noise_sigma", "vignetting", "exposure"});
  ImageEffects& e = scene->image;
  e.blur_sigma = image.Double("blur_sigma", e.blur_sigma);
  e.noise_sigma = image.Double("noise_sigma", e.noise_sigma);
  e.vignetting = image.Double("vignetting", e.vignetting);
  e.exposure = image.Double("exposure", e.exposure);
  WithContext(source, "", [&] { e.Check(); return 0; });
}

}  // namespace

Scene ParseSceneYaml(const std::string& yaml_text, const std::string& source_name,
                     const std::string& base_dir) {
  const YAML::Node root = yaml::LoadYaml(yaml_text, source_name);
  StrictMap top(root, source_name, "",
                {"seed", "camchain", "target", "boards", "planes", "trajectory", "image"});
  Scene scene;
  scene.source = source_name;
  const int64_t seed = top.Int("seed", 1);
  if (seed < 0) throw InputError(source_name, "seed", "expected an integer >= 0");
  scene.seed = static_cast<uint64_t>(seed);
  ReadCameras(top, source_name, base_dir, &scene);
  ReadTargets(top, source_name, base_dir, &scene);
  ReadPlanes(top, source_name, &scene);
  ReadTrajectory(top, source_name, base_dir, &scene);
  ReadImage(top, source_name, &scene);
  for (size_t i = 0; i < scene.boards.size(); ++i) {
    WithContext(source_name, "boards[" + std::to_string(i) + "]", [&] {
      MakeBoardTexture(scene.boards[i].board, scene.boards[i].texture);
      return 0;
    });
  }
  for (size_t i = 0; i < scene.planes.size(); ++i) {
    const ScenePlane& plane = scene.planes[i];
    const std::string field = "planes[" + std::to_string(i) + "]";
    try {
      MakePlaneTexture(plane.size.x(), plane.size.y(), plane.texture);
    } catch (const InputError& e) {
      throw InputError(source_name, field + (e.field() == "size" ? "." : ".texture.") + e.field(),
                       e.problem());
    }
  }
  return scene;
}

std::vector<BoardTexture> MakeBoardTextures(const Scene& scene) {
  std::vector<BoardTexture> textures;
  for (const SceneBoard& b : scene.boards) textures.push_back(MakeBoardTexture(b.board, b.texture));
  return textures;
}

std::vector<BoardTexture> MakePlaneTextures(const Scene& scene) {
  std::vector<BoardTexture> textures;
  for (const ScenePlane& p : scene.planes) {
    textures.push_back(MakePlaneTexture(p.size.x(), p.size.y(), p.texture));
  }
  return textures;
}

std::vector<BoardView> BoardViews(const Scene& scene,
                                  const std::vector<BoardTexture>& board_textures, int camera,
                                  const Rigid3& T_world_rig, int frame) {
  RIGCAL_CHECK_EQ(board_textures.size(), scene.boards.size());
  const Rigid3 T_cam_world = scene.T_cam_rig[camera] * T_world_rig.Inverse();
  std::vector<BoardView> views;
  for (size_t b = 0; b < scene.boards.size(); ++b) {
    views.push_back(
        {&scene.boards[b].board, &board_textures[b], T_cam_world * scene.boards[b].PoseAt(frame)});
  }
  for (size_t b = 0; b < scene.boards.size(); ++b) {
    for (const Rigid3& T_world_copy : scene.boards[b].copies) {
      views.push_back({&scene.boards[b].board, &board_textures[b], T_cam_world * T_world_copy});
    }
  }
  return views;
}

std::vector<PlaneView> PlaneViews(const Scene& scene,
                                  const std::vector<BoardTexture>& plane_textures, int camera,
                                  const Rigid3& T_world_rig) {
  RIGCAL_CHECK_EQ(plane_textures.size(), scene.planes.size());
  const Rigid3 T_cam_world = scene.T_cam_rig[camera] * T_world_rig.Inverse();
  std::vector<PlaneView> views;
  for (size_t p = 0; p < scene.planes.size(); ++p) {
    views.push_back({&plane_textures[p], T_cam_world * scene.planes[p].T_world_plane});
  }
  return views;
}

Scene ReadSceneYaml(const std::string& path) {
  const std::string text = ReadFileToString(path);
  return ParseSceneYaml(text, path, std::filesystem::path(path).parent_path().string());
}

}  // namespace rigcal
