// SelectCameraModel on corners from the renderer's geometry (true pixels plus noise) of the
// strongly distorted rational lens of tools/bench/scenes/lens_models_checkerboard.yaml:
// the rational model is chosen over radtan-4, whose held-out RMS it rejects; the verdicts
// and scores are consistent; too few frames fall back without cross-validation.
#include "rigcal/pose/model_selection.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "rigcal/render/observe.h"
#include "rigcal/render/scene.h"
#include "rigcal/render/trajectory.h"

namespace rigcal {
namespace {

CameraObservations RationalLens(int frames, double sigma_px) {
  const Scene scene = ReadSceneYaml(std::string(RIGCAL_SOURCE_DIR) +
                                    "/tools/bench/scenes/lens_models_checkerboard.yaml");
  Trajectory t = MakeTrajectory(scene);
  t.timestamps_ns.resize(frames);
  t.T_world_rig.resize(frames);
  return ObserveScene(scene, t, sigma_px, 1904).at(0);  // cam0: the rational lens
}

TEST(ModelSelection, RationalLensRejectsRadtanByHeldOutRms) {
  const CameraObservations obs = RationalLens(24, 0.05);
  ModelSelectionOptions options;
  // ds-none too: the wide-angle calibration path (focal search, three starts) sanitized.
  options.candidates = {CameraModelId::kPinholeRadtan, CameraModelId::kPinholeRational,
                        CameraModelId::kDoubleSphere};
  const ModelSelectionResult r = SelectCameraModel(obs, IntrinsicsCalibrationOptions(), options);
  ASSERT_TRUE(r.cross_validated) << r.summary;
  EXPECT_EQ(r.chosen, CameraModelId::kPinholeRational) << r.summary;
  ASSERT_EQ(r.candidates.size(), 3u);
  EXPECT_TRUE(r.candidates[2].fitted) << r.candidates[2].verdict;
  const ModelCandidateResult& radtan = r.candidates[0];
  const ModelCandidateResult& rational = r.candidates[1];
  std::printf("[ measured ] radtan: train %.4f px, held-out %.4f px; rational: train %.4f px, "
              "held-out %.4f px over %d corners\n",
              radtan.rms_px, radtan.heldout_rms_px, rational.rms_px, rational.heldout_rms_px,
              rational.heldout_corners);
  EXPECT_EQ(rational.verdict, "chosen");
  EXPECT_EQ(radtan.verdict.rfind("rejected: held-out RMS", 0), 0u) << radtan.verdict;
  EXPECT_GT(radtan.heldout_rms_px, 3.0 * rational.heldout_rms_px);
  // Both are scored on the same corners, and held-out RMS is not below training RMS by
  // much (a held-out view's pose is fitted to it, its intrinsics are not).
  EXPECT_EQ(radtan.heldout_corners, rational.heldout_corners);
  EXPECT_GT(rational.heldout_rms_px, 0.9 * rational.rms_px);
  // 2D noise of 0.05 px per axis: about 0.07 px per corner.
  EXPECT_LT(rational.heldout_rms_px, 0.1);
}

TEST(ModelSelection, TooFewFramesFallBack) {
  const CameraObservations obs = RationalLens(6, 0.05);
  const ModelSelectionResult r = SelectCameraModel(obs, IntrinsicsCalibrationOptions());
  EXPECT_FALSE(r.cross_validated);
  EXPECT_EQ(r.chosen, CameraModelId::kPinholeRadtan);
  EXPECT_NE(r.summary.find("too few to cross-validate"), std::string::npos) << r.summary;
}

}  // namespace
}  // namespace rigcal
