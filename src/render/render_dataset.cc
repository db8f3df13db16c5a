#include "rigcal/render/render_dataset.h"

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "rigcal/io/target_yaml.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"
#include "rigcal/util/option_names.h"
#include "rigcal/util/parallel.h"

namespace rigcal {
namespace fs = std::filesystem;
namespace {

std::string PoseFields(const Rigid3& T) {
  char buffer[256];
  const Eigen::Quaterniond& q = T.rotation;
  std::snprintf(buffer, sizeof(buffer), "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g",
                T.translation.x(), T.translation.y(), T.translation.z(), q.x(), q.y(), q.z(),
                q.w());
  return buffer;
}

std::string EncodePng(const GrayImage& image, int compression) {
  const cv::Mat mat(image.height, image.width, CV_8UC1, const_cast<uint8_t*>(image.pixels.data()));
  std::vector<uchar> buffer;
  RIGCAL_CHECK(cv::imencode(".png", mat, buffer, {cv::IMWRITE_PNG_COMPRESSION, compression}));
  return std::string(buffer.begin(), buffer.end());
}

// Prepares OUT: refuses to mix with an existing dataset unless overwriting,
// and then removes the files a previous render wrote.
void PrepareOutDir(const std::string& out_dir, int num_cameras, bool overwrite) {
  std::error_code ec;
  if (fs::exists(out_dir) && !fs::is_directory(out_dir)) {
    throw InputError(out_dir, OptionName("RenderDataset::out_dir"), "exists and is not a folder");
  }
  const bool has_dataset = fs::exists(fs::path(out_dir) / "target.yaml") ||
                           fs::exists(fs::path(out_dir) / "groundtruth") ||
                           fs::exists(fs::path(out_dir) / "cam0");
  if (has_dataset && !overwrite) {
    throw InputError(out_dir, OptionName("RenderDataset::out_dir"),
                     "already holds a dataset (target.yaml, cam0/ or groundtruth/); pass " +
                         OptionName("RenderDataset::overwrite") +
                         " to replace its images and ground truth");
  }
  if (has_dataset) {
    for (int c = 0;; ++c) {
      const fs::path cam = fs::path(out_dir) / ("cam" + std::to_string(c));
      if (!fs::is_directory(cam)) {
        if (c >= num_cameras) break;
        continue;
      }
      for (const auto& entry : fs::directory_iterator(cam)) {
        if (entry.path().extension() == ".png") fs::remove(entry.path(), ec);
      }
    }
    for (const char* name : {"camchain.yaml", "rig_poses.csv", "boards.csv", "board_to_board.csv",
                             "cam_board_poses.csv", "corners.csv", "planes.csv", "board_prints.csv"}) {
      fs::remove(fs::path(out_dir) / "groundtruth" / name, ec);
    }
  }
  for (int c = 0; c < num_cameras; ++c) {
    fs::create_directories(fs::path(out_dir) / ("cam" + std::to_string(c)), ec);
    if (ec) {
      throw InputError(out_dir, OptionName("RenderDataset::out_dir"),
                       "cannot create camera folder: " + ec.message());
    }
  }
  fs::create_directories(fs::path(out_dir) / "groundtruth", ec);
  if (ec) {
    throw InputError(out_dir, OptionName("RenderDataset::out_dir"),
                     "cannot create groundtruth/: " + ec.message());
  }
}

// Writes target.yaml and groundtruth/ (render_dataset.h); returns the number
// of visible corners written.
long long WriteGroundTruth(const Scene& scene, const Trajectory& trajectory,
                           const std::vector<std::vector<std::vector<BoardView>>>& views,
                           const std::vector<std::vector<std::vector<CornerTruth>>>& corners,
                           const std::string& out_dir) {
  const int num_frames = trajectory.NumFrames();
  const int num_cameras = static_cast<int>(scene.cameras.size());
  const int num_boards = static_cast<int>(scene.boards.size());
  const fs::path gt = fs::path(out_dir) / "groundtruth";
  WriteTargetYaml((fs::path(out_dir) / "target.yaml").string(), scene.targets);
  WriteCamchainYaml((gt / "camchain.yaml").string(), scene.camchain);
  WriteFileAtomically((gt / "rig_poses.csv").string(), PosesCsvToString(trajectory));
  std::string boards_csv = "# board_id,tx,ty,tz,qx,qy,qz,qw  (T_world_board)\n";
  std::string b2b_csv = "# board_a,board_b,tx,ty,tz,qx,qy,qz,qw  (T_boarda_boardb)\n";
  for (int b = 0; b < num_boards; ++b) {
    const SceneBoard& sb = scene.boards[b];
    boards_csv += std::to_string(sb.board.id()) + "," + PoseFields(sb.T_world_board) + "\n";
    if (b > 0) {
      b2b_csv += std::to_string(scene.boards[0].board.id()) + "," + std::to_string(sb.board.id()) +
                 "," + PoseFields(scene.boards[0].T_world_board.Inverse() * sb.T_world_board) + "\n";
    }
  }
  WriteFileAtomically((gt / "boards.csv").string(), boards_csv);
  std::string extra_csv;  // copies and moves, only for scenes that have them
  for (const SceneBoard& sb : scene.boards) {
    for (const Rigid3& T : sb.copies) {
      extra_csv += std::to_string(sb.board.id()) + ",copy,0," + PoseFields(T) + "\n";
    }
    if (sb.moved_from_frame >= 0) {
      extra_csv += std::to_string(sb.board.id()) + ",moved," + std::to_string(sb.moved_from_frame) +
                   "," + PoseFields(sb.T_world_board_moved) + "\n";
    }
  }
  if (!extra_csv.empty()) {
    WriteFileAtomically((gt / "board_prints.csv").string(),
                        "# board_id,kind,from_frame,tx,ty,tz,qx,qy,qz,qw  (T_world_board of a "
                        "further print, or of a board moved from that frame on)\n" +
                            extra_csv);
  }
  WriteFileAtomically((gt / "board_to_board.csv").string(), b2b_csv);
  if (!scene.planes.empty()) {
    std::string planes_csv =
        "# plane_id,w,h,tx,ty,tz,qx,qy,qz,qw  (T_world_plane; textured rectangle [0,w]x[0,h] of "
        "its "
        "z = 0, metres)\n";
    char size[96];
    for (const ScenePlane& plane : scene.planes) {
      std::snprintf(size, sizeof(size), "%.17g,%.17g", plane.size.x(), plane.size.y());
      planes_csv +=
          std::to_string(plane.id) + "," + size + "," + PoseFields(plane.T_world_plane) + "\n";
    }
    WriteFileAtomically((gt / "planes.csv").string(), planes_csv);
  }
  std::string poses_csv =
      "# timestamp_ns,camera,board_id,num_visible_corners,tx,ty,tz,qx,qy,qz,qw  (T_cam_board)\n";
  std::string corners_csv = "# timestamp_ns,camera,board_id,corner_id,u,v  (pixels, OpenCV convention)\n";
  long long num_corners = 0;
  char buffer[256];
  for (int f = 0; f < num_frames; ++f) {
    const std::string ts = std::to_string(trajectory.timestamps_ns[f]);
    for (int c = 0; c < num_cameras; ++c) {
      for (int b = 0; b < num_boards; ++b) {
        int count = 0;
        for (const CornerTruth& corner : corners[f][c]) count += corner.board_id == scene.boards[b].board.id();
        poses_csv += ts + "," + std::to_string(c) + "," + std::to_string(scene.boards[b].board.id()) +
                     "," + std::to_string(count) + "," + PoseFields(views[f][c][b].T_cam_board) + "\n";
      }
      for (const CornerTruth& corner : corners[f][c]) {
        std::snprintf(buffer, sizeof(buffer), "%s,%d,%d,%d,%.17g,%.17g\n", ts.c_str(), c,
                      corner.board_id, corner.corner_id, corner.pixel.x(), corner.pixel.y());
        corners_csv += buffer;
        ++num_corners;
      }
    }
  }
  WriteFileAtomically((gt / "cam_board_poses.csv").string(), poses_csv);
  WriteFileAtomically((gt / "corners.csv").string(), corners_csv);

  return num_corners;
}

}  // namespace

void RenderOptions::Check() const {
  if (num_threads < 0 || num_threads > 256) {
    throw InputError("", OptionName("RenderOptions::num_threads"),
                     "is " + std::to_string(num_threads) + "; expected 0..256");
  }
  if (max_frames < 0) {
    throw InputError("", OptionName("RenderOptions::max_frames"),
                     "is " + std::to_string(max_frames) + "; expected >= 0");
  }
  if (png_compression < 0 || png_compression > 9) {
    throw InputError("", "png_compression", "expected 0..9");
  }
}

std::string RenderSummary::BriefReport() const {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "rendered %d frames x %d cameras, %lld visible corners, in %.2f s on %d threads "
                "(%.1f ms per image)",
                num_frames, num_cameras, num_corners, seconds, num_threads, ms_per_image);
  return buffer;
}

RenderSummary RenderDataset(const Scene& scene, const RenderOptions& options,
                            const std::string& out_dir) {
  options.Check();
  Trajectory trajectory = MakeTrajectory(scene);
  if (options.max_frames > 0 && options.max_frames < trajectory.NumFrames()) {
    trajectory.timestamps_ns.resize(options.max_frames);
    trajectory.T_world_rig.resize(options.max_frames);
  }
  const int num_frames = trajectory.NumFrames();
  const int num_cameras = static_cast<int>(scene.cameras.size());
  const int num_threads = ThreadsFor(num_frames, options.num_threads);

  const std::vector<BoardTexture> textures = MakeBoardTextures(scene);
  const std::vector<BoardTexture> plane_textures = MakePlaneTextures(scene);
  PrepareOutDir(out_dir, num_cameras, options.overwrite);
  std::vector<CameraRayMap> rays;
  for (const Camera& camera : scene.cameras) rays.emplace_back(camera, num_threads);
  const BackgroundTexture background(MixSeed(scene.seed, 0xb6ULL));

  // Per frame and camera: the views and the visible corners.
  std::vector<std::vector<std::vector<BoardView>>> views(num_frames,
                                                          std::vector<std::vector<BoardView>>(num_cameras));
  std::vector<std::vector<std::vector<CornerTruth>>> corners(
      num_frames, std::vector<std::vector<CornerTruth>>(num_cameras));
  for (int f = 0; f < num_frames; ++f) {
    for (int c = 0; c < num_cameras; ++c) {
      views[f][c] = BoardViews(scene, textures, c, trajectory.T_world_rig[f], f);
    }
  }

  const auto start = std::chrono::steady_clock::now();
  ParallelFor(num_frames, num_threads, [&](int f) {
    for (int c = 0; c < num_cameras; ++c) {
      const Rigid3 T_world_cam = trajectory.T_world_rig[f] * scene.T_cam_rig[c].Inverse();
      const std::vector<PlaneView> planes =
          PlaneViews(scene, plane_textures, c, trajectory.T_world_rig[f]);
      const std::vector<double> radiance =
          RenderRadiance(rays[c], views[f][c], planes, T_world_cam.RotationMatrix(), background);
      const GrayImage image =
          ApplyEffects(radiance, scene.cameras[c].width, scene.cameras[c].height, scene.image,
                       MixSeed(scene.seed, 0x6e6fULL, static_cast<uint64_t>(f), static_cast<uint64_t>(c)));
      corners[f][c] = VisibleCorners(scene.cameras[c], views[f][c], planes);
      const fs::path path = fs::path(out_dir) / ("cam" + std::to_string(c)) /
                            (std::to_string(trajectory.timestamps_ns[f]) + ".png");
      WriteFileAtomically(path.string(), EncodePng(image, options.png_compression));
    }
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const long long num_corners = WriteGroundTruth(scene, trajectory, views, corners, out_dir);

  RenderSummary summary;
  summary.num_frames = num_frames;
  summary.num_cameras = num_cameras;
  summary.num_corners = num_corners;
  summary.num_threads = num_threads;
  summary.seconds = seconds;
  summary.ms_per_image = num_frames * num_cameras > 0 ? 1000.0 * seconds / (num_frames * num_cameras) : 0.0;
  return summary;
}

}  // namespace rigcal
