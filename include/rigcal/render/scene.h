// Render scenes: the rig's cameras, the boards and their poses, the rig
// trajectory and the image effects, read from a scene YAML file:
//
//   seed: 7                        # optional (default 1): background, trajectory, noise
//   camchain: camchain.yaml        # path relative to the scene file, or the
//                                  #   camchain.yaml content inline (cam0: ..., cam1: ...);
//                                  #   every camera n >= 1 needs T_cn_cnm1. Rig frame = cam0.
//   target: target.yaml            # path relative to the scene file, or the
//                                  #   target.yaml content inline (README, "Conventions")
//   boards:                        # one entry per board of the target, by board id
//     - id: 0
//       T_world_board: {rotation: [rx, ry, rz], translation: [x, y, z]}
//                                  # rotation vector (axis * angle, radians), metres
//       flavour: kalibr            # optional, AprilGrids: kalibr (2-bit border, corner
//                                  #   squares) or apriltag (1-bit border, none)
//       margin: 0.044              # optional white margin around the pattern, metres
//       copies:                    # optional: more prints of this board (same tag ids, same
//         - {rotation: [...], translation: [...]}   # geometry) at these T_world_board poses,
//                                  #   as when a rig's cameras each face a print of one PDF
//       moved:                     # optional: the board is moved during the recording:
//         from_frame: 15           #   frames >= from_frame (0-based) see it at this pose
//         T_world_board: {rotation: [...], translation: [...]}
//                                  # A board rendered `apriltag` is written to the
//                                  #   dataset's target.yaml with tagBorderBits: 1; a target
//                                  #   board with tagBorderBits: 1 defaults to (and must
//                                  #   be) apriltag.
//   planes:                        # optional: textured rectangles (walls, floor, posters)
//     - id: 0                      # >= 0, unique
//       T_world_plane: {rotation: [rx, ry, rz], translation: [x, y, z]}
//                                  # the rectangle is [0, w] x [0, h] of the plane's z = 0
//       size: [3.0, 2.5]           # w, h, metres
//       texture:                   # optional, PlaneTextureOptions (plane_texture.h)
//         seed: 5                  #   default: derived from the scene seed and the id
//         cell_size: 0.02          #   finest squares, metres
//         levels: 4                #   squares of 1..2^(levels-1) cells
//         split_probability: 0.6
//                                  # Textured on both sides (exact area integration over
//                                  #   each pixel, as boards); the nearest board or plane
//                                  #   along a ray wins, the background lies behind all.
//   trajectory:
//     type: listed                 # poses from a CSV (trajectory.h), path relative to the scene:
//     poses: poses.csv
//     # or
//     type: sweep                  # generated, see SweepOptions for the meaning of each key
//     num_frames: 20
//     start_time_ns: 1600000000000000000
//     frame_period_ns: 50000000
//     T_world_rig: {rotation: [0, 0, 0], translation: [0, 0, 0]}
//     pivot: [0, 0, 1.0]
//     max_tilt: 0.5                # radians
//     max_roll: 0.4                # radians
//     translation_jitter: [0.1, 0.1, 0.2]
//     rotation_step: [0.35, 1.05]  # optional [min, max] between consecutive frames, radians
//     min_visible_fraction: 0.5
//     board_cameras: [0]           # optional, BoardVisibility (trajectory.h): cameras that
//                                  #   must see min_visible_fraction of a board (default:
//                                  #   all cameras not in boardless_cameras)
//     boardless_cameras: [1]       # optional: cameras that must see no board corner
//     max_attempts_per_frame: 20000
//     # or
//     type: smooth                 # generated, sums of sinusoids, see SmoothOptions
//     num_frames: 120
//     start_time_ns: 1600000000000000000
//     frame_period_ns: 50000000
//     T_world_rig: {rotation: [0, 0, 0], translation: [0, 0, 0]}
//     pivot: [0, 0, 0.5]
//     rotation_amplitude: [0.3, 0.35, 0.6]    # radians, about rig x, y, z
//     rotation_period: [60, 48, 78]           # frames
//     translation_amplitude: [0.04, 0.03, 0.05]  # metres, along rig x, y, z
//     translation_period: [60, 80, 50]        # frames
//     rotation_step: [0.0175, 0.0698]  # optional [min, max] between consecutive frames, radians
//     min_visible_fraction: 0.9     # board_cameras, boardless_cameras as for the sweep
//     max_attempts: 20              # phase draws tried before an InputError
//   image:                         # optional, ImageEffects (renderer.h)
//     blur_sigma: 0.6              # pixels
//     noise_sigma: 2.0             # grey levels
//     vignetting: 0.3
//     exposure: 1.0
//
// Parsing is strict: every problem (YAML syntax, unknown or missing keys,
// wrong types, invalid values, unreadable referenced files, boards missing
// from or unknown to the target) throws one InputError naming the scene
// file (or the referenced file) and the key, e.g. "trajectory.max_tilt".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rigcal/board/board.h"
#include "rigcal/camera/camera.h"
#include "rigcal/geometry/rigid3.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/render/board_texture.h"
#include "rigcal/render/plane_texture.h"
#include "rigcal/render/renderer.h"
#include "rigcal/render/trajectory.h"

namespace rigcal {

struct SceneBoard {
  Board board;                  // from the target (tag_border_bits as the flavour)
  BoardTextureOptions texture;  // flavour, margin
  Rigid3 T_world_board;         // maps board points into the world
  std::vector<Rigid3> copies;   // T_world_board of further prints of the same board
  int moved_from_frame = -1;    // >= 0: from this frame on the board is at T_world_board_moved
  Rigid3 T_world_board_moved;

  // The board's pose in frame `frame` (-1: its initial pose).
  const Rigid3& PoseAt(int frame) const {
    return moved_from_frame >= 0 && frame >= moved_from_frame ? T_world_board_moved
                                                              : T_world_board;
  }
};

struct ScenePlane {
  int id = 0;
  Rigid3 T_world_plane;                            // maps plane points into the world
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  // w, h, metres
  PlaneTextureOptions texture;
};

enum class TrajectoryType { kListed, kSweep, kSmooth };

struct Scene {
  std::string source;   // the scene file (for messages)
  uint64_t seed = 1;
  Camchain camchain;    // as read; written to groundtruth/camchain.yaml
  std::vector<Camera> cameras;
  std::vector<Rigid3> T_cam_rig;  // T_cam_rig[0] = identity (rig = cam0)
  TargetSet targets;
  std::vector<SceneBoard> boards;  // same order as targets.boards()
  std::vector<ScenePlane> planes;  // as listed in the file
  TrajectoryType trajectory_type = TrajectoryType::kSweep;
  Trajectory listed;     // kListed: the poses read from the CSV
  SweepOptions sweep;    // kSweep
  SmoothOptions smooth;  // kSmooth
  ImageEffects image;
};

// Reads and validates a scene file (format above); relative paths in it are
// resolved against the file's folder.
Scene ReadSceneYaml(const std::string& path);
// Same from text; `source_name` names the file in errors and `base_dir`
// resolves relative paths.
Scene ParseSceneYaml(const std::string& yaml_text, const std::string& source_name,
                     const std::string& base_dir);

// The scene's trajectory: the listed poses, or the generated sweep or smooth
// trajectory (which use the cameras, boards and planes for their visibility
// constraint). Throws InputError (field "trajectory") when the sweep finds no
// admissible pose for a frame or no smooth attempt meets the constraints.
Trajectory MakeTrajectory(const Scene& scene);

// The textures of the scene's boards and planes, in scene order.
std::vector<BoardTexture> MakeBoardTextures(const Scene& scene);
std::vector<BoardTexture> MakePlaneTextures(const Scene& scene);

// The boards and planes as camera `camera` of the rig sees them at rig pose
// T_world_rig; `board_textures` and `plane_textures` as made above (kept
// alive by the caller: the views point into them). Board views come in scene
// order, then one per copy (SceneBoard::copies), board by board; `frame` picks
// the pose of a moved board (-1: the initial pose).
std::vector<BoardView> BoardViews(const Scene& scene,
                                  const std::vector<BoardTexture>& board_textures, int camera,
                                  const Rigid3& T_world_rig, int frame = -1);
std::vector<PlaneView> PlaneViews(const Scene& scene,
                                  const std::vector<BoardTexture>& plane_textures, int camera,
                                  const Rigid3& T_world_rig);

}  // namespace rigcal
