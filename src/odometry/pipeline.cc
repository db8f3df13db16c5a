#include "pipeline.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>

#include "bundle_adjustment.h"
#include "rigcal/util/error.h"
#include "two_view.h"
#include "vo_geometry.h"

namespace rigcal::vo {
namespace {

constexpr double kDegree = M_PI / 180.0;

Eigen::Matrix3d ToEigen3(const cv::Mat& m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = m.at<double>(i, j);
  }
  return r;
}

// cv::solvePnPRansac on normalised points (K = I), EPnP minimal samples and
// an iterative refinement on the inliers; `threshold` on the normalised plane.
bool PnpRansac(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image,
               double threshold, Rigid3* cam_from_world) {
  cv::Mat rvec, tvec, inliers;
  try {
    if (!cv::solvePnPRansac(object, image, cv::Mat::eye(3, 3, CV_64F), cv::noArray(), rvec, tvec,
                            false, 100, static_cast<float>(threshold), 0.999, inliers,
                            cv::SOLVEPNP_ITERATIVE)) {
      return false;
    }
  } catch (const cv::Exception&) {
    return false;
  }
  cv::Mat rotation;
  cv::Rodrigues(rvec, rotation);
  *cam_from_world = Rigid3(ToEigen3(rotation), Eigen::Vector3d(tvec.at<double>(0),
                                                               tvec.at<double>(1),
                                                               tvec.at<double>(2)));
  return true;
}

}  // namespace

Pipeline::Pipeline(const Camera& camera, const VisualOdometryOptions& options, int frame_count)
    : camera_(camera), options_(options), tracker_(camera, options) {
  focal_ = 0.5 * (camera.fx() + camera.fy());
  map_.frames.resize(frame_count);
  tracked_.assign(frame_count, 0);
}

void Pipeline::AddObservations(int index, const std::vector<TrackedFeature>& features) {
  map_.tracks.resize(tracker_.NumIds());
  Frame& frame = map_.frames[index];
  for (const TrackedFeature& feature : features) {
    Eigen::Vector2d normalized;
    if (!camera_.UnprojectToNormalized(feature.pixel, &normalized)) continue;
    Observation observation;
    observation.frame = index;
    observation.pixel = feature.pixel;
    observation.normalized = normalized;
    map_.tracks[feature.id].observations.push_back(observation);
    frame.tracks.push_back(feature.id);
  }
}

bool Pipeline::AddFrame(int index, const cv::Mat& image) {
  RIGCAL_CHECK(index > last_processed_ && index < static_cast<int>(map_.frames.size()));
  RIGCAL_CHECK(lost_frame_ < 0) << "AddFrame after tracking was lost";
  last_processed_ = index;
  map_.frames[index].readable = true;
  ++readable_;
  if (first_readable_ < 0) first_readable_ = index;
  int tracked = 0;
  const std::vector<TrackedFeature> features =
      tracker_.Process(index, image, &tracked);
  tracked_[index] = tracked;
  AddObservations(index, features);
  const int count = static_cast<int>(map_.frames[index].tracks.size());
  if (count > most_features_ || most_features_frame_ < 0) {
    most_features_ = count;
    most_features_frame_ = index;
  }
  if (!initialised_) {
    TryInitialise(index);
    return true;
  }
  if (!Localise(index)) {
    lost_frame_ = index;
    lost_candidates_ = last_candidates_;
    lost_inliers_ = last_inliers_;
    return false;
  }
  if (NeedKeyframe(index)) AddKeyframe(index);
  return true;
}

void Pipeline::TryInitialise(int index) {
  const Frame& frame = map_.frames[index];
  if (static_cast<int>(frame.tracks.size()) < options_.min_features) {
    reference_ = -1;  // no texture here: start again at the next textured frame
    return;
  }
  if (reference_ < 0) {
    reference_ = index;
    return;
  }
  std::vector<int> ids;
  std::vector<Eigen::Vector2d> from, to;
  std::vector<double> flow;
  for (int id : frame.tracks) {
    const Track& track = map_.tracks[id];
    const Observation* a = track.Find(reference_);
    const Observation* b = track.Find(index);
    if (a == nullptr || b == nullptr) continue;
    ids.push_back(id);
    from.push_back(a->normalized);
    to.push_back(b->normalized);
    flow.push_back((b->pixel - a->pixel).norm());
  }
  if (static_cast<int>(ids.size()) < options_.init_min_points) {
    reference_ = index;  // too few tracks survived since the reference
    return;
  }
  if (Median(flow) < 0.5) {  // no motion at all
    if (best_parallax_deg_ < 0.0) best_parallax_deg_ = 0.0;
    return;
  }
  const TwoViewMotion motion =
      EstimateTwoViewMotion(from, to, options_.ransac_threshold_px / focal_, focal_);
  most_rotation_residual_px_ = std::max(most_rotation_residual_px_, motion.rotation_residual_px);
  // A pure rotation explains the flow: the parallax is not real.
  const double parallax_deg = motion.rotation_residual_px < options_.init_min_rotation_residual_px
                                  ? 0.0
                                  : motion.parallax_deg;
  if (parallax_deg > best_parallax_deg_) {
    best_parallax_deg_ = parallax_deg;
    best_from_ = reference_;
    best_to_ = index;
  }
  if (parallax_deg < options_.init_min_parallax_deg ||
      motion.inlier_count < options_.init_min_points) {
    return;
  }
  std::vector<int> inlier_ids;
  for (size_t i = 0; i < ids.size(); ++i) {
    if (motion.inliers[i]) inlier_ids.push_back(ids[i]);
  }
  init_parallax_deg_ = parallax_deg;
  Initialise(index, Rigid3(motion.rotation, motion.translation), inlier_ids);
}

bool Pipeline::Initialise(int index, const Rigid3& current_from_reference,
                          const std::vector<int>& ids) {
  Frame& reference = map_.frames[reference_];
  Frame& current = map_.frames[index];
  reference.cam_from_world = Rigid3::Identity();
  current.cam_from_world = current_from_reference;
  reference.localised = current.localised = true;
  std::vector<int> points;
  for (int id : ids) {
    if (TriangulateTrack(id)) points.push_back(id);
  }
  if (static_cast<int>(points.size()) < options_.init_min_points) {
    for (int id : points) map_.tracks[id].has_point = false;
    reference.localised = current.localised = false;
    return false;
  }
  AdjustmentOptions adjustment{options_.huber_px, 2 * options_.window_iterations};
  BundleAdjust(camera_, {index}, {reference_}, points, false, adjustment, &map_);
  // Gauge: baseline = 1 VO unit (the reference stays the identity).
  const double baseline = CameraCentre(current).norm();
  for (int id : points) map_.tracks[id].point_in_world /= baseline;
  current.cam_from_world.translation /= baseline;
  for (int id : points) {
    Track& track = map_.tracks[id];
    for (int f : {reference_, index}) {
      Observation* observation = track.Find(f);
      if (ReprojectionError(camera_, map_.frames[f], track, *observation) >
          options_.max_reprojection_px) {
        observation->outlier = true;
        track.bad = true;
      }
    }
  }
  initialised_ = true;
  init_from_ = reference_;
  init_to_ = index;
  reference.keyframe = current.keyframe = true;
  keyframes_ = {reference_, index};
  for (int f = reference_ + 1; f < index; ++f) {
    if (map_.frames[f].readable) Localise(f);
  }
  return true;
}

bool Pipeline::TriangulateTrack(int id) {
  Track& track = map_.tracks[id];
  if (track.has_point || track.bad) return false;
  std::vector<Rigid3> poses;
  std::vector<Eigen::Vector2d> normalized;
  std::vector<const Observation*> used;
  for (const Observation& observation : track.observations) {
    if (observation.outlier || !map_.frames[observation.frame].localised) continue;
    poses.push_back(map_.frames[observation.frame].cam_from_world);
    normalized.push_back(observation.normalized);
    used.push_back(&observation);
  }
  if (poses.size() < 2) return false;
  double widest = 0.0;
  for (size_t i = 1; i < poses.size(); ++i) {
    widest = std::max(widest, RayAngle(poses[0], normalized[0], poses[i], normalized[i]));
  }
  if (widest < options_.min_triangulation_parallax_deg * kDegree) return false;
  Eigen::Vector3d point;
  if (!TriangulateLinear(poses, normalized, &point)) return false;
  track.point_in_world = point;
  for (size_t i = 0; i < poses.size(); ++i) {
    if (!((poses[i] * point).z() > 0.0) ||
        ReprojectionError(camera_, map_.frames[used[i]->frame], track, *used[i]) >
            options_.max_reprojection_px) {
      return false;
    }
  }
  track.has_point = true;
  return true;
}

bool Pipeline::PredictPose(int index, Rigid3* cam_from_world) const {
  // The two nearest localised frames on the nearer side, extrapolated at
  // constant velocity (or the nearest alone).
  const int count = static_cast<int>(map_.frames.size());
  int nearest = -1;
  for (int d = 1; d < count && nearest < 0; ++d) {
    for (int f : {index - d, index + d}) {
      if (f >= 0 && f < count && map_.frames[f].localised) {
        nearest = f;
        break;
      }
    }
  }
  if (nearest < 0) return false;
  *cam_from_world = map_.frames[nearest].cam_from_world;
  const int direction = nearest < index ? -1 : 1;
  for (int f = nearest + direction; f >= 0 && f < count; f += direction) {
    if (!map_.frames[f].localised) continue;
    const Rigid3 step = map_.frames[nearest].cam_from_world * map_.frames[f].cam_from_world.Inverse();
    const double ratio = static_cast<double>(index - nearest) / (nearest - f);
    *cam_from_world = ExpSE3(ratio * LogSE3(step)) * map_.frames[nearest].cam_from_world;
    break;
  }
  return true;
}

int Pipeline::ClassifyObservations(int index, const std::vector<int>& ids) {
  int inliers = 0;
  const Frame& frame = map_.frames[index];
  for (int id : ids) {
    Track& track = map_.tracks[id];
    Observation* observation = track.Find(index);
    observation->outlier = !(ReprojectionError(camera_, frame, track, *observation) <=
                             options_.max_reprojection_px);
    inliers += !observation->outlier;
  }
  return inliers;
}

bool Pipeline::Localise(int index) {
  Frame& frame = map_.frames[index];
  std::vector<int> ids;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (int id : frame.tracks) {
    Track& track = map_.tracks[id];
    if (!track.HasGoodPoint()) continue;
    const Observation* observation = track.Find(index);
    ids.push_back(id);
    object.emplace_back(track.point_in_world.x(), track.point_in_world.y(),
                        track.point_in_world.z());
    image.emplace_back(observation->normalized.x(), observation->normalized.y());
  }
  last_candidates_ = static_cast<int>(ids.size());
  last_inliers_ = 0;
  if (last_candidates_ < options_.min_pnp_inliers) return false;
  // Candidate starts: PnP-RANSAC on the normalised points, and the pose
  // predicted at constant velocity (PnP on nearly planar maps can return the
  // mirrored solution with the points behind the camera). The start with more
  // inliers (in front, within max_reprojection_px) is refined.
  std::vector<Rigid3> starts;
  Rigid3 start;
  if (PnpRansac(object, image, options_.max_reprojection_px / focal_, &start)) {
    starts.push_back(start);
  }
  Rigid3 predicted;
  if (PredictPose(index, &predicted)) starts.push_back(predicted);
  int best = -1;
  Rigid3 best_start;
  for (const Rigid3& candidate : starts) {
    frame.cam_from_world = candidate;
    const int count = ClassifyObservations(index, ids);
    if (count > best) {
      best = count;
      best_start = candidate;
    }
  }
  last_inliers_ = std::max(best, 0);
  if (best < options_.min_pnp_inliers) return false;
  frame.cam_from_world = best_start;
  ClassifyObservations(index, ids);
  frame.localised = true;
  const AdjustmentOptions adjustment{options_.huber_px, options_.window_iterations};
  int inlier_count = 0;
  for (int pass = 0; pass < 2; ++pass) {
    RefinePose(camera_, index, adjustment, &map_);
    inlier_count = ClassifyObservations(index, ids);
  }
  last_inliers_ = inlier_count;
  if (inlier_count < options_.min_pnp_inliers) {
    frame.localised = false;
    return false;
  }
  return true;
}

bool Pipeline::NeedKeyframe(int index) const {
  const int last = keyframes_.back();
  if (index - last >= options_.max_keyframe_gap) return true;
  const Frame& frame = map_.frames[index];
  const Frame& keyframe = map_.frames[last];
  int in_keyframe = 0;
  for (int id : keyframe.tracks) {
    const Track& track = map_.tracks[id];
    const Observation* observation = track.Find(last);
    in_keyframe += track.HasGoodPoint() && !observation->outlier;
  }
  int in_both = 0;
  std::vector<double> angles;
  for (int id : frame.tracks) {
    const Track& track = map_.tracks[id];
    const Observation* here = track.Find(index);
    const Observation* there = track.Find(last);
    if (there == nullptr || here->outlier || there->outlier) continue;
    angles.push_back(RayAngle(keyframe.cam_from_world, there->normalized, frame.cam_from_world,
                              here->normalized));
    in_both += track.HasGoodPoint();
  }
  if (Median(angles) >= options_.keyframe_parallax_deg * kDegree) return true;
  return in_keyframe > 0 && in_both < options_.keyframe_tracked_ratio * in_keyframe;
}

void Pipeline::AddKeyframe(int index) {
  map_.frames[index].keyframe = true;
  keyframes_.push_back(index);
  Triangulate(index);
  WindowAdjust();
}

int Pipeline::Triangulate(int index) {
  int added = 0;
  if (index >= 0) {
    for (int id : map_.frames[index].tracks) added += TriangulateTrack(id);
  } else {
    for (int id = 0; id < static_cast<int>(map_.tracks.size()); ++id) added += TriangulateTrack(id);
  }
  return added;
}

void Pipeline::WindowAdjust() {
  const int window = std::min<int>(options_.window_keyframes, keyframes_.size());
  const std::vector<int> in_window(keyframes_.end() - window, keyframes_.end());
  std::vector<char> is_keyframe(map_.frames.size(), 0), is_window(map_.frames.size(), 0);
  for (int f : keyframes_) is_keyframe[f] = 1;
  for (int f : in_window) is_window[f] = 1;
  std::vector<int> tracks;
  std::vector<char> is_fixed(map_.frames.size(), 0);
  std::vector<char> track_used(map_.tracks.size(), 0);
  for (int f : in_window) {
    for (int id : map_.frames[f].tracks) {
      const Track& track = map_.tracks[id];
      if (track_used[id] || !track.HasGoodPoint()) continue;
      int keyframe_observations = 0;
      for (const Observation& o : track.observations) {
        keyframe_observations += is_keyframe[o.frame] && !o.outlier;
      }
      if (keyframe_observations < 2) continue;
      track_used[id] = 1;
      tracks.push_back(id);
      for (const Observation& o : track.observations) {
        if (is_keyframe[o.frame] && !is_window[o.frame]) is_fixed[o.frame] = 1;
      }
    }
  }
  std::sort(tracks.begin(), tracks.end());
  std::vector<int> variable(in_window.begin() + 1, in_window.end());
  std::vector<int> fixed = {in_window.front()};
  for (int f = 0; f < static_cast<int>(map_.frames.size()); ++f) {
    if (is_fixed[f]) fixed.push_back(f);
  }
  BundleAdjust(camera_, variable, fixed, tracks, false,
               {options_.huber_px, options_.window_iterations}, &map_);
  for (int id : tracks) {
    Track& track = map_.tracks[id];
    int good = 0;
    for (Observation& o : track.observations) {
      if (!map_.frames[o.frame].localised) continue;
      const double error = ReprojectionError(camera_, map_.frames[o.frame], track, o);
      if (is_keyframe[o.frame] && error > options_.max_reprojection_px) o.outlier = true;
      good += !o.outlier && std::isfinite(error);
    }
    if (good < 2) track.bad = true;
  }
}

std::vector<int> Pipeline::LocalisedFrames() const {
  std::vector<int> frames;
  for (int f = 0; f < static_cast<int>(map_.frames.size()); ++f) {
    if (map_.frames[f].localised) frames.push_back(f);
  }
  return frames;
}

void Pipeline::FinalAdjust() {
  const AdjustmentOptions adjustment{options_.huber_px, options_.final_iterations};
  std::vector<int> all_tracks(map_.tracks.size());
  for (int id = 0; id < static_cast<int>(all_tracks.size()); ++id) all_tracks[id] = id;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> variable;
    for (int f : LocalisedFrames()) {
      if (f != init_from_) variable.push_back(f);
    }
    BundleAdjust(camera_, variable, {init_from_}, all_tracks, false, adjustment, &map_);
    if (pass == 1) break;
    // Robust sigma of the residuals, per axis, then reject beyond final_outlier_sigmas.
    std::vector<double> components;
    for (const Track& track : map_.tracks) {
      if (!track.HasGoodPoint()) continue;
      for (const Observation& o : track.observations) {
        if (o.outlier || !map_.frames[o.frame].localised) continue;
        Eigen::Vector2d projected;
        if (!camera_.Project(map_.frames[o.frame].cam_from_world * track.point_in_world,
                             &projected)) {
          continue;
        }
        components.push_back(std::abs(projected.x() - o.pixel.x()));
        components.push_back(std::abs(projected.y() - o.pixel.y()));
      }
    }
    const double threshold = options_.final_outlier_sigmas * 1.4826 * Median(components);
    std::vector<int> inliers_per_frame(map_.frames.size(), 0);
    for (Track& track : map_.tracks) {
      if (!track.HasGoodPoint()) continue;
      int good = 0;
      for (Observation& o : track.observations) {
        if (o.outlier || !map_.frames[o.frame].localised) continue;
        if (!(ReprojectionError(camera_, map_.frames[o.frame], track, o) <= threshold)) {
          o.outlier = true;
        } else {
          ++good;
        }
      }
      if (good < 2) track.bad = true;
      if (track.bad) continue;
      for (const Observation& o : track.observations) {
        if (!o.outlier && map_.frames[o.frame].localised) ++inliers_per_frame[o.frame];
      }
    }
    for (int f : LocalisedFrames()) {
      if (f != init_from_ && f != init_to_ && inliers_per_frame[f] < options_.min_pnp_inliers) {
        map_.frames[f].localised = false;
      }
    }
  }
}

void Pipeline::Rescale() {
  const double baseline = CameraCentre(map_.frames[init_to_]).norm();
  if (!(baseline > 0.0)) return;
  for (Frame& frame : map_.frames) {
    if (frame.localised) frame.cam_from_world.translation /= baseline;
  }
  for (Track& track : map_.tracks) track.point_in_world /= baseline;
}

void Pipeline::Finish(const std::vector<std::string>& frame_ids, VisualOdometryResult* result) {
  const int count = static_cast<int>(map_.frames.size());
  if (!initialised_) {
    Diagnose(frame_ids, result);
    FillStats(result);
    return;
  }
  // Frames before the initialisation pair (backwards, each extends the map's
  // reach) and any left out, up to the loss.
  const int end = lost_frame_ >= 0 ? lost_frame_ : count;
  for (int f = init_from_ - 1; f >= 0; --f) {
    if (map_.frames[f].readable && !map_.frames[f].localised) Localise(f);
  }
  for (int f = init_from_ + 1; f < end; ++f) {
    if (map_.frames[f].readable && !map_.frames[f].localised) Localise(f);
  }
  Triangulate(-1);
  FinalAdjust();
  Rescale();
  const std::vector<int> frames = LocalisedFrames();
  const int origin = static_cast<int>(std::find(frames.begin(), frames.end(), init_from_) -
                                      frames.begin());
  const int scale = static_cast<int>(std::find(frames.begin(), frames.end(), init_to_) -
                                     frames.begin());
  const PoseCovariance covariance =
      ComputePoseCovariance(camera_, map_, frames, origin, scale, options_.huber_px);
  pose_cov_ = covariance.clustered;
  sigma_px_ = covariance.sigma_px;
  rms_px_ = covariance.rms_px;
  final_points_ = covariance.points;
  final_observations_ = covariance.observations;

  result->T_world_cam.assign(count, Rigid3::Identity());
  result->localised.assign(count, false);
  result->keyframe.assign(count, false);
  result->reprojection_rms_px.assign(count, -1.0);
  for (size_t l = 0; l < frames.size(); ++l) {
    result->reprojection_rms_px[frames[l]] = covariance.frame_rms_px[l];
  }
  for (int f : frames) {
    result->T_world_cam[f] = map_.frames[f].cam_from_world.Inverse();
    result->localised[f] = true;
    result->keyframe[f] = map_.frames[f].keyframe;
  }
  result->pose_cov = pose_cov_;
  result->pose_cov_independent = covariance.independent;
  result->cov_frames = frames;
  FillStats(result);
  result->status = lost_frame_ >= 0 ? VoStatus::kLost : VoStatus::kOk;
  result->message = TrackedMessage(frame_ids, result->stats);
}

std::string Pipeline::TrackedMessage(const std::vector<std::string>& frame_ids,
                                     const VoTrackStats& s) const {
  const int count = static_cast<int>(map_.frames.size());
  std::ostringstream message;
  message.setf(std::ios::fixed);
  message.precision(2);
  if (lost_frame_ >= 0) {
    message << "tracking lost at frame " << frame_ids[lost_frame_] << " (index " << lost_frame_
            << "): " << lost_candidates_ << " map points tracked, " << lost_inliers_
            << " pose inliers (min_pnp_inliers = " << options_.min_pnp_inliers << "); frames "
            << frame_ids[lost_frame_] << ".." << frame_ids[count - 1]
            << " are not localised, the " << s.frames_localised
            << " localised frames before are valid (fast motion, blur or a view without texture?)";
  } else {
    message << "localised " << s.frames_localised << " of " << s.frames_total << " frames ("
            << s.keyframes << " keyframes, " << s.map_points << " map points), initialised on frames "
            << s.init_from << " and " << s.init_to << " (parallax " << s.init_parallax_deg
            << " deg), reprojection RMS " << s.reprojection_rms_px << " px";
  }
  return message.str();
}

void Pipeline::Diagnose(const std::vector<std::string>& frame_ids,
                        VisualOdometryResult* result) const {
  const int count = static_cast<int>(map_.frames.size());
  result->T_world_cam.assign(count, Rigid3::Identity());
  result->localised.assign(count, false);
  result->keyframe.assign(count, false);
  std::ostringstream message;
  message.setf(std::ios::fixed);
  message.precision(2);
  if (readable_ < 2) {
    result->status = VoStatus::kNoImages;
    message << "only " << readable_ << " of " << count
            << " images are readable; visual odometry needs at least two";
  } else if (most_features_ < options_.min_features) {
    result->status = VoStatus::kNoTexture;
    message << "no texture in frames " << frame_ids[first_readable_] << ".."
            << frame_ids[last_processed_] << ": at most " << most_features_
            << " trackable corners in a frame (frame " << frame_ids[most_features_frame_]
            << "), min_features = " << options_.min_features
            << "; the images are flat, dark or out of focus";
  } else {
    result->status = VoStatus::kNoParallax;
    message << "cannot initialise on frames " << frame_ids[first_readable_] << ".."
            << frame_ids[last_processed_]
            << ": the largest median rotation-compensated parallax was "
            << std::max(best_parallax_deg_, 0.0) << " deg";
    if (best_from_ >= 0 && best_parallax_deg_ > 0.0) {
      message << " (frames " << frame_ids[best_from_] << " and " << frame_ids[best_to_] << ")";
    }
    message << ", init_min_parallax_deg = " << options_.init_min_parallax_deg
            << "; a pure rotation explains the flow to within " << most_rotation_residual_px_
            << " px (init_min_rotation_residual_px = " << options_.init_min_rotation_residual_px
            << "): the camera did not translate enough (still or only rotating), so depth and "
               "scale are unobservable";
  }
  result->message = message.str();
}

void Pipeline::FillStats(VisualOdometryResult* result) const {
  VoTrackStats& s = result->stats;
  const int count = static_cast<int>(map_.frames.size());
  s.frames_total = count;
  s.frames_read = readable_;
  std::vector<double> tracked;
  for (int f = 0; f < count; ++f) {
    if (map_.frames[f].readable && f != first_readable_ && f <= last_processed_) {
      tracked.push_back(tracked_[f]);
    }
  }
  result->tracked_features = tracked_;
  s.median_tracked_features = Median(tracked);
  s.min_tracked_features =
      tracked.empty() ? 0 : static_cast<int>(*std::min_element(tracked.begin(), tracked.end()));
  if (!initialised_) return;
  const std::vector<int> frames = LocalisedFrames();
  s.frames_localised = static_cast<int>(frames.size());
  s.keyframes = 0;
  for (int f : frames) s.keyframes += map_.frames[f].keyframe;
  s.map_points = final_points_;
  s.observations = final_observations_;
  s.reprojection_rms_px = rms_px_;
  s.pixel_sigma_px = sigma_px_;
  s.init_from = result->frame_ids.empty() ? std::to_string(init_from_)
                                          : result->frame_ids[init_from_];
  s.init_to = result->frame_ids.empty() ? std::to_string(init_to_) : result->frame_ids[init_to_];
  s.init_parallax_deg = init_parallax_deg_;
  std::vector<double> depths;
  for (const Track& track : map_.tracks) {
    if (!track.HasGoodPoint()) continue;
    for (const Observation& o : track.observations) {
      if (o.outlier || !map_.frames[o.frame].localised) continue;
      depths.push_back((map_.frames[o.frame].cam_from_world * track.point_in_world).z());
    }
  }
  s.median_point_depth = Median(depths);
  s.path_length = 0.0;
  for (size_t i = 1; i < frames.size(); ++i) {
    s.path_length +=
        (CameraCentre(map_.frames[frames[i]]) - CameraCentre(map_.frames[frames[i - 1]])).norm();
  }
  if (frames.size() >= 2 && pose_cov_.size() > 0) {
    const Eigen::Vector3d first = CameraCentre(map_.frames[frames.front()]);
    const Eigen::Vector3d last = CameraCentre(map_.frames[frames.back()]);
    const double distance = (last - first).norm();
    const int n = static_cast<int>(frames.size());
    s.end_to_end_relative_sigma =
        distance > 0.0 ? std::sqrt(DistanceVariance(pose_cov_, 0, n - 1, first, last)) / distance
                       : 0.0;
  }
}

}  // namespace rigcal::vo
