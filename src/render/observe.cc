#include "rigcal/render/observe.h"

#include <algorithm>
#include <map>
#include <string>

#include "rigcal/render/renderer.h"
#include "rigcal/util/random.h"

namespace rigcal {

std::vector<CameraObservations> ObserveScene(const Scene& scene, const Trajectory& trajectory,
                                             double sigma_px, uint64_t seed, int min_corners) {
  const std::vector<BoardTexture> textures = MakeBoardTextures(scene);
  const int num_cameras = static_cast<int>(scene.cameras.size());
  std::vector<CameraObservations> out(num_cameras);
  for (int c = 0; c < num_cameras; ++c) {
    out[c].camera_name = "cam" + std::to_string(c);
    out[c].width = scene.cameras[c].width;
    out[c].height = scene.cameras[c].height;
  }
  Random rng(seed);
  for (int f = 0; f < trajectory.NumFrames(); ++f) {
    for (int c = 0; c < num_cameras; ++c) {
      const std::vector<BoardView> views =
          BoardViews(scene, textures, c, trajectory.T_world_rig[f], f);
      std::map<int, BoardObservation> boards;
      for (const CornerTruth& t : VisibleCorners(scene.cameras[c], views, 2.0)) {
        BoardObservation& b = boards[t.board_id];
        b.board_id = t.board_id;
        CornerObservation corner;
        corner.corner_id = t.corner_id;
        const double du = rng.Normal(sigma_px), dv = rng.Normal(sigma_px);
        corner.pixel = t.pixel + Eigen::Vector2d(du, dv);
        corner.point_in_board = scene.targets.FindBoardById(t.board_id)->CornerPoint(t.corner_id);
        corner.sigma_px = sigma_px;
        b.corners.push_back(corner);
      }
      FrameObservations frame;
      frame.frame_id = std::to_string(trajectory.timestamps_ns[f]);
      for (auto& [id, b] : boards) {
        if (b.NumCorners() < min_corners) continue;
        std::sort(b.corners.begin(), b.corners.end(),
                  [](const CornerObservation& x, const CornerObservation& y) {
                    return x.corner_id < y.corner_id;
                  });
        frame.result.boards.push_back(std::move(b));
      }
      frame.result.status =
          frame.result.boards.empty() ? DetectionStatus::kNoBoard : DetectionStatus::kOk;
      out[c].frames.push_back(std::move(frame));
    }
  }
  return out;
}

}  // namespace rigcal
