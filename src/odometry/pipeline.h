// The visual odometry's state machine (initialisation, tracking, keyframes,
// windowed and final adjustment) over the frames of one sequence. Private to
// the odometry module; RunMonocularOdometry (visual_odometry.cc) reads the
// images and feeds them here.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "feature_tracker.h"
#include "rigcal/camera/camera.h"
#include "rigcal/odometry/visual_odometry.h"
#include "vo_map.h"

namespace rigcal::vo {

class Pipeline {
 public:
  // `camera` and `options` checked by the caller; they must outlive the pipeline.
  Pipeline(const Camera& camera, const VisualOdometryOptions& options, int frame_count);

  // Processes frame `index` (increasing between calls; 8-bit, one channel,
  // the camera's size). Returns false once tracking is lost: the pipeline then
  // takes no more frames.
  bool AddFrame(int index, const cv::Mat& image);

  // Localises what is left, runs the final adjustment and the covariance, and
  // fills result's status, message, poses, flags, covariance and stats
  // (frame_ids, skipped_images and the stats' times are the caller's).
  void Finish(const std::vector<std::string>& frame_ids, VisualOdometryResult* result);

 private:
  void AddObservations(int index, const std::vector<TrackedFeature>& features);
  void TryInitialise(int index);
  // Map from the reference and frame `index` (T_index_reference with a unit
  // baseline, tracks `ids`); false (state unchanged) with too few points.
  bool Initialise(int index, const Rigid3& current_from_reference, const std::vector<int>& ids);
  // PnP-RANSAC and motion-only adjustment; on success the frame is localised.
  bool Localise(int index);
  // Pose of frame `index` extrapolated from the nearest localised frames.
  bool PredictPose(int index, Rigid3* cam_from_world) const;
  // Marks the observations in `index` of tracks `ids` as outliers or not by
  // their reprojection error; returns the inliers.
  int ClassifyObservations(int index, const std::vector<int>& ids);
  bool NeedKeyframe(int index) const;
  void AddKeyframe(int index);
  // Triangulates tracks seen in `index` (all tracks when index < 0) that have
  // no point yet. Returns the number of new points.
  int Triangulate(int index);
  bool TriangulateTrack(int id);
  void WindowAdjust();
  // Final adjustment over all localised frames with outlier rejection.
  void FinalAdjust();
  void Rescale();
  void Diagnose(const std::vector<std::string>& frame_ids, VisualOdometryResult* result) const;
  // The sentence for kOk / kLost.
  std::string TrackedMessage(const std::vector<std::string>& frame_ids,
                             const VoTrackStats& stats) const;
  void FillStats(VisualOdometryResult* result) const;
  std::vector<int> LocalisedFrames() const;

  const Camera& camera_;
  const VisualOdometryOptions& options_;
  double focal_ = 1.0;  // mean focal length, pixels per normalised unit
  FeatureTracker tracker_;
  Map map_;
  std::vector<int> tracked_;   // features tracked from the previous frame
  int readable_ = 0;
  int first_readable_ = -1;
  int last_processed_ = -1;
  // Initialisation.
  bool initialised_ = false;
  int reference_ = -1;
  int init_from_ = -1;
  int init_to_ = -1;
  double init_parallax_deg_ = 0.0;
  double best_parallax_deg_ = -1.0;
  double most_rotation_residual_px_ = 0.0;
  int best_from_ = -1;
  int best_to_ = -1;
  int most_features_ = 0;
  int most_features_frame_ = -1;
  // Tracking.
  std::vector<int> keyframes_;
  int lost_frame_ = -1;
  int lost_candidates_ = 0;   // map points / inliers of the lost frame
  int lost_inliers_ = 0;
  int last_candidates_ = 0;   // of the last Localise call
  int last_inliers_ = 0;
  // Final adjustment.
  double sigma_px_ = 0.0;
  double rms_px_ = 0.0;
  int final_points_ = 0;
  int final_observations_ = 0;
  Eigen::MatrixXd pose_cov_;
};

}  // namespace rigcal::vo
