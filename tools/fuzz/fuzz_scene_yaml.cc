// ParseSceneYaml (the scene file `rigcal render` reads) on arbitrary text: it
// either returns a validated scene or throws InputError; anything else
// escaping, a sanitizer report or a parse that runs past libFuzzer's timeout
// is a finding. Relative paths resolve against a folder that does not exist,
// so a scene naming a trajectory CSV must fail cleanly too. A scene that
// parses must be consistent: one rig transform per camera, one placement per
// board, and every camera must project a point on its optical axis (the
// parser validated its intrinsics; projecting exercises them).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <Eigen/Core>

#include "rigcal/camera/camera.h"
#include "rigcal/render/scene.h"
#include "rigcal/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rigcal::Scene scene =
        rigcal::ParseSceneYaml(text, "fuzz/scene.yaml", "/nonexistent-rigcal-fuzz");
    if (scene.cameras.empty() || scene.T_cam_rig.size() != scene.cameras.size()) std::abort();
    if (scene.boards.size() != scene.targets.boards().size()) std::abort();
    for (const rigcal::Camera& camera : scene.cameras) {
      Eigen::Vector2d pixel;
      (void)camera.Project(Eigen::Vector3d(0, 0, 1), &pixel);
    }
  } catch (const rigcal::InputError&) {
    return 0;
  }
  return 0;
}
