#include "rigcal/data/frame_sync.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "rigcal/data/dataset.h"

namespace rigcal {
namespace {

std::string ListIds(const std::vector<std::string>& ids, int max_listed) {
  std::ostringstream s;
  for (int i = 0; i < static_cast<int>(ids.size()) && i < max_listed; ++i) {
    s << (i == 0 ? "" : ", ") << ids[i];
  }
  if (static_cast<int>(ids.size()) > max_listed) {
    s << ", ... (" << ids.size() - max_listed << " more)";
  }
  return s.str();
}

}  // namespace

std::vector<std::string> FrameSynchronization::CompleteFrameIds() const {
  std::vector<std::string> ids;
  for (size_t f = 0; f < frame_ids.size(); ++f) {
    if (std::none_of(state[f].begin(), state[f].end(),
                     [](FrameState s) { return s == FrameState::kMissing; })) {
      ids.push_back(frame_ids[f]);
    }
  }
  return ids;
}

std::vector<std::string> FrameSynchronization::ObservedByAllFrameIds() const {
  std::vector<std::string> ids;
  for (size_t f = 0; f < frame_ids.size(); ++f) {
    if (std::all_of(state[f].begin(), state[f].end(),
                    [](FrameState s) { return s == FrameState::kObserved; })) {
      ids.push_back(frame_ids[f]);
    }
  }
  return ids;
}

std::vector<std::string> FrameSynchronization::PartialFrameIds() const {
  std::vector<std::string> ids;
  for (size_t f = 0; f < frame_ids.size(); ++f) {
    if (std::any_of(state[f].begin(), state[f].end(),
                    [](FrameState s) { return s == FrameState::kMissing; })) {
      ids.push_back(frame_ids[f]);
    }
  }
  return ids;
}

std::string FrameSynchronization::Report(int max_listed) const {
  std::ostringstream s;
  s << frame_ids.size() << " frames over " << camera_names.size() << " cameras: "
    << CompleteFrameIds().size() << " with every camera's image, " << ObservedByAllFrameIds().size()
    << " with a board seen by every camera, " << PartialFrameIds().size()
    << " that only some cameras have\n";
  for (size_t c = 0; c < camera_names.size(); ++c) {
    std::vector<std::string> missing, no_board;
    for (size_t f = 0; f < frame_ids.size(); ++f) {
      if (state[f][c] == FrameState::kMissing) missing.push_back(frame_ids[f]);
      if (state[f][c] == FrameState::kNoBoard) no_board.push_back(frame_ids[f]);
    }
    if (!missing.empty()) {
      s << "  " << camera_names[c] << " lacks " << missing.size()
        << " frames: " << ListIds(missing, max_listed) << "\n";
    }
    if (!no_board.empty()) {
      s << "  " << camera_names[c] << " sees no board in " << no_board.size()
        << " frames: " << ListIds(no_board, max_listed) << "\n";
    }
  }
  return s.str();
}

FrameSynchronization SynchronizeFrames(const std::vector<CameraObservations>& cameras) {
  FrameSynchronization sync;
  const int num_cameras = static_cast<int>(cameras.size());
  std::map<std::string, std::vector<int>, NaturalOrder> index;
  for (int c = 0; c < num_cameras; ++c) {
    sync.camera_names.push_back(cameras[c].camera_name);
    for (size_t i = 0; i < cameras[c].frames.size(); ++i) {
      auto [it, inserted] =
          index.try_emplace(cameras[c].frames[i].frame_id, std::vector<int>(num_cameras, -1));
      if (it->second[c] < 0) it->second[c] = static_cast<int>(i);
    }
  }
  for (const auto& [id, indices] : index) {
    sync.frame_ids.push_back(id);
    sync.frame_index.push_back(indices);
    std::vector<FrameState> states(num_cameras, FrameState::kMissing);
    for (int c = 0; c < num_cameras; ++c) {
      if (indices[c] < 0) continue;
      const DetectionResult& result = cameras[c].frames[indices[c]].result;
      states[c] = result.boards.empty() ? FrameState::kNoBoard : FrameState::kObserved;
    }
    sync.state.push_back(states);
  }
  return sync;
}

int FrameSynchronization::Index(const std::string& frame_id) const {
  const auto it = std::lower_bound(frame_ids.begin(), frame_ids.end(), frame_id, NaturalLess);
  return it != frame_ids.end() && *it == frame_id ? static_cast<int>(it - frame_ids.begin()) : -1;
}

std::vector<PosePair> MakePosePairs(const CameraBoardPoses& a, int board_a,
                                    const CameraBoardPoses& b, int board_b,
                                    const FrameSynchronization* frames) {
  std::vector<const BoardPose*> used_a;
  for (const BoardPose& pose : a.poses) {
    if (pose.board_id == board_a && pose.IsUsable()) used_a.push_back(&pose);
  }
  std::stable_sort(used_a.begin(), used_a.end(), [](const BoardPose* x, const BoardPose* y) {
    return NaturalLess(x->frame_id, y->frame_id);
  });
  std::vector<PosePair> pairs;
  const std::string* last = nullptr;  // one pair per frame
  for (const BoardPose* pose_a : used_a) {
    const BoardPose* pose_b = b.Find(pose_a->frame_id, board_b);
    if (pose_b == nullptr || !pose_b->IsUsable()) continue;
    if (last != nullptr && *last == pose_a->frame_id) continue;
    last = &pose_a->frame_id;
    PosePair pair;
    pair.a = pose_a->BoardFromCam();
    pair.b = pose_b->BoardFromCam();
    pair.frame = frames != nullptr ? frames->Index(pose_a->frame_id) : -1;
    pairs.push_back(pair);
  }
  return pairs;
}

}  // namespace rigcal
