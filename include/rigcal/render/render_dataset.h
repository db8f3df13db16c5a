// Renders a scene into a dataset folder (README, "Conventions" layout) with its
// ground truth:
//
//   OUT/target.yaml                     the scene's boards (tagBorderBits: 1 for apriltag flavour)
//   OUT/camN/<timestamp_ns>.png         8-bit grayscale, one per frame and camera
//   OUT/groundtruth/camchain.yaml       the true camera chain (Kalibr format)
//   OUT/groundtruth/rig_poses.csv       T_world_rig per frame (trajectory.h format)
//   OUT/groundtruth/boards.csv          board_id,tx,ty,tz,qx,qy,qz,qw: T_world_board
//   OUT/groundtruth/board_to_board.csv  board_a,board_b,tx,...,qw: T_boarda_boardb,
//                                       a = the first board, b = every other board
//   OUT/groundtruth/cam_board_poses.csv timestamp_ns,camera,board_id,num_visible_corners,
//                                       tx,ty,tz,qx,qy,qz,qw: T_cam_board, every frame,
//                                       camera and board
//   OUT/groundtruth/corners.csv         timestamp_ns,camera,board_id,corner_id,u,v: every
//                                       visible corner (VisibleCorners) of every image,
//                                       true pixel position, OpenCV convention
//   OUT/groundtruth/planes.csv          plane_id,w,h,tx,ty,tz,qx,qy,qz,qw: T_world_plane and
//                                       the size of the textured rectangle [0,w]x[0,h] of
//                                       the plane's z = 0 (only when the scene has planes)
// Translations in metres, unit quaternions (x y z w), 17 significant digits.
// Every file is written atomically. Frames are rendered in parallel; the
// output is bit-identical for any thread count.
#pragma once

#include <string>

#include "rigcal/render/scene.h"

namespace rigcal {

struct RenderOptions {
  // Worker threads over frames; 0 = std::thread::hardware_concurrency().
  int num_threads = 0;
  // Render only the first `max_frames` frames of the trajectory (0 = all).
  int max_frames = 0;
  // Allow OUT to hold a dataset already: its camN/*.png and groundtruth/
  // files are replaced (other files are left alone). Without it, an OUT with
  // target.yaml, groundtruth/ or camN/ is an InputError.
  bool overwrite = false;
  int png_compression = 3;  // zlib level 0..9 (3: ~2% larger than 9, twice as fast)
  // Throws InputError naming the option (--threads, --frames, ...).
  void Check() const;
};

struct RenderSummary {
  int num_frames = 0;
  int num_cameras = 0;
  long long num_corners = 0;   // visible corners over all images
  int num_threads = 0;
  double seconds = 0.0;        // wall time of the frame loop (render + encode + write)
  double ms_per_image = 0.0;   // seconds / images, milliseconds
  std::string BriefReport() const;
};

// Renders `scene` into `out_dir` (created if missing). Throws InputError for
// an unusable out_dir (exists as a file, holds a dataset without
// `overwrite`, not writable); nothing is written before the scene's
// trajectory has been generated successfully.
RenderSummary RenderDataset(const Scene& scene, const RenderOptions& options,
                            const std::string& out_dir);

}  // namespace rigcal
