// Synthetic detections of a scene, without rendering its pixels: every board corner that
// VisibleCorners (renderer.h) says a camera sees, 2 px or more inside the image, at its true
// pixel plus N(0, sigma_px^2) noise per axis (seeded), with sigma_px as its reported sigma,
// as a detector would return it. For benchmarks and tests at the length of a calibration
// video (thousands of frames), where rendering and detecting every image would dominate.
#pragma once

#include <cstdint>
#include <vector>

#include "rigcal/data/observation.h"
#include "rigcal/render/scene.h"
#include "rigcal/render/trajectory.h"

namespace rigcal {

// One CameraObservations per scene camera ("cam0", ...), one frame per trajectory frame
// (named by its timestamp), boards seen with fewer than `min_corners` corners left out.
// Deterministic in `seed`.
std::vector<CameraObservations> ObserveScene(const Scene& scene, const Trajectory& trajectory,
                                             double sigma_px, uint64_t seed, int min_corners = 8);

}  // namespace rigcal
