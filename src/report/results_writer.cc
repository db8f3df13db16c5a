#include "rigcal/report/results_writer.h"

#include <cctype>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kRadToDeg = 180.0 / M_PI;

// Finite numbers as numbers, the rest as null (JSON has no NaN or inf).
Json Number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json MatrixJson(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (int r = 0; r < m.rows(); ++r) {
    Json row = Json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(Number(m(r, c)));
    rows.push_back(row);
  }
  return rows;
}

Json VectorJson(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(Number(x));
  return a;
}

// A command-line value as a JSON number: an integer when it reads as one in full, else a
// double; a string when it is neither.
Json NumberFromText(const std::string& text) {
  try {
    size_t used = 0;
    const long long i = std::stoll(text, &used);
    if (used == text.size()) return Json(i);
    const double d = std::stod(text, &used);
    if (used == text.size()) return Number(d);
  } catch (const std::exception&) {
  }
  return Json(text);
}

// The numbers that decide a run's outcome besides its options: thresholds of the gates,
// the outlier tests and the estimators, under CalibrateOptions' field names.
Json ThresholdsJson(const CalibrateOptions& o) {
  Json j;
  j["consistency_alpha"] = o.consistency_alpha;
  j["consistency_max_variance_factor"] = o.consistency_max_variance_factor;
  j["chi2_inflation_threshold"] = o.chi2_inflation_threshold;
  j["prediction_disagreement_factor"] = o.prediction_disagreement_factor;
  j["pixel_level"] = o.pixel_level;
  const IntrinsicsCalibrationOptions& in = o.intrinsics_options;
  j["intrinsics"] = {{"huber_loss_px", in.huber_loss_px},
                     {"outlier_rms_factor", in.outlier_rms_factor},
                     {"outlier_min_rms_px", in.outlier_min_rms_px},
                     {"max_rejection_rounds", in.max_rejection_rounds},
                     {"min_corners_per_frame", in.min_corners_per_frame},
                     {"min_frames", in.min_frames}};
  const BoardPoseOptions& bp = o.pose_options;
  j["board_pose"] = {{"min_corners", bp.min_corners},
                     {"noise_model", PixelNoiseModelName(bp.noise_model)},
                     {"min_residual_sigma_px", bp.min_residual_sigma_px},
                     {"max_condition_number", bp.max_condition_number},
                     {"max_rms_px", bp.max_rms_px}};
  j["model_c"] = {{"motion_pairs", MotionPairSelectionName(o.odometry_options.selection)},
                  {"min_rotation_rad", o.odometry_options.min_rotation_rad},
                  {"max_frames", o.odometry_options.max_frames}};
  const EstimatorOptions& e = o.estimator_options;
  j["estimator"] = {{"maximum_likelihood", e.maximum_likelihood},
                    {"max_iterations", e.max_iterations},
                    {"reject_outliers", e.reject_outliers},
                    {"outlier_probability", e.outlier_probability},
                    {"max_outlier_fraction", e.max_outlier_fraction},
                    {"unobservable_eigenvalue", e.unobservable_eigenvalue},
                    {"weak_eigenvalue", e.weak_eigenvalue}};
  return j;
}

Json ProvenanceJson(const CalibrationReport& report) {
  const RunProvenance& p = report.provenance;
  Json j;
  j["rigcal_version"] = p.version;
  j["command_line"] = p.command_line;
  Json options = Json::object();
  for (const RunProvenance::Option& o : p.options) {
    Json values = Json::array();
    for (const std::string& v : o.values) values.push_back(o.number ? NumberFromText(v) : Json(v));
    options[o.key] = o.list || values.size() != 1 ? values : values[0];
  }
  j["options"] = options;
  j["threads_used"] = report.options.num_threads;
  j["thresholds"] = ThresholdsJson(report.options);
  return j;
}

Json CameraJson(const CameraReport& c) {
  const CameraIntrinsics in = FromCamera(c.camera);
  Json j;
  j["name"] = c.name;
  j["camera_model"] = CameraModelName(c.camera.model_id);
  j["intrinsics"] = VectorJson({in.intrinsics.begin(), in.intrinsics.end()});
  j["distortion_model"] = in.distortion_model;
  j["distortion_coeffs"] = VectorJson(in.distortion_coeffs);
  if (!in.opencv_distortion_coeffs.empty()) {
    j["opencv_distortion_coeffs"] = VectorJson(in.opencv_distortion_coeffs);
  }
  j["params"] = VectorJson(c.camera.params);  // rigcal's storage order, as params_names
  j["resolution"] = {in.width, in.height};
  j["intrinsics_given"] = c.intrinsics_given;
  j["params_sigma"] = VectorJson(c.params_sigma);
  j["params_names"] = CameraModelParamNames(c.camera.model_id);  // of params_sigma, in order
  if (c.model_selection) {
    Json candidates = Json::array();
    for (const ModelCandidateResult& m : c.model_selection->candidates) {
      candidates.push_back({{"camera_model", CameraModelName(m.model)},
                            {"num_params", m.num_params},
                            {"rms_px", m.fitted ? Number(m.rms_px) : Json(nullptr)},
                            {"heldout_rms_px",
                             m.heldout_rms_px >= 0 ? Number(m.heldout_rms_px) : Json(nullptr)},
                            {"heldout_corners", m.heldout_corners},
                            {"verdict", m.verdict}});
    }
    j["model_selection"] = {{"cross_validated", c.model_selection->cross_validated},
                            {"chosen", CameraModelName(c.model_selection->chosen)},
                            {"summary", c.model_selection->summary},
                            {"candidates", candidates}};
  }
  if (!c.radial_structure.empty()) j["radial_structure"] = c.radial_structure;
  const IntrinsicsAssessment& q = c.intrinsics;
  j["intrinsics_status"] = IntrinsicsStatusName(q.status);
  if (q.status != IntrinsicsStatus::kGiven && q.status != IntrinsicsStatus::kFailed) {
    j["intrinsics_assessment"] = {
        {"relative_sigma", {{"fx", Number(q.rel_sigma_fx)},
                            {"fy", Number(q.rel_sigma_fy)},
                            {"cx", Number(q.rel_sigma_cx)},
                            {"cy", Number(q.rel_sigma_cy)}}},
        {"tilt_range_deg", {Number(q.tilt_range_x_deg), Number(q.tilt_range_y_deg)}},
        {"coverage", Number(q.coverage)},
        {"rms_over_expected", Number(q.rms_over_expected)},
        {"weak_parameters", q.weak_parameters},
        {"reasons", q.reasons},
        {"advice", q.advice}};
  } else {
    j["intrinsics_assessment"] = {{"rms_over_expected", Number(q.rms_over_expected)},
                                  {"reasons", q.reasons}};
  }
  j["reprojection_rms_px"] = Number(c.reprojection_rms_px);
  j["num_images"] = c.num_images;
  j["num_frames_used"] = c.num_frames_used;
  j["num_corners"] = c.num_corners;
  j["rejected_frames"] = c.rejected_frames;
  j["odometry"] = c.odometry;
  if (c.odometry == "visual") {
    // No wall time here: results.json must be the same for the same input.
    const VoTrackStats& t = c.vo.stats;
    j["visual_odometry"] = {
        {"status", c.vo.status},
        {"message", c.vo.message},
        {"frames_total", t.frames_total},
        {"frames_read", t.frames_read},
        {"frames_localised", t.frames_localised},
        {"keyframes", t.keyframes},
        {"map_points", t.map_points},
        {"observations", t.observations},
        {"median_tracked_features", Number(t.median_tracked_features)},
        {"min_tracked_features", t.min_tracked_features},
        {"reprojection_rms_px", Number(t.reprojection_rms_px)},
        {"pixel_sigma_px", Number(t.pixel_sigma_px)},
        {"init_frames", {t.init_from, t.init_to}},
        {"init_parallax_deg", Number(t.init_parallax_deg)},
        {"median_point_depth_vo_units", Number(t.median_point_depth)},
        {"path_length_vo_units", Number(t.path_length)},
        {"end_to_end_relative_sigma", Number(t.end_to_end_relative_sigma)},
        {"skipped_images", c.vo.skipped_images}};
  }
  return j;
}

Json ObservabilityJson(const ObservabilityDiagnosis& o) {
  Json j;
  j["eigenvalues"] = VectorJson(std::vector<double>(o.eigenvalues.data(),
                                                    o.eigenvalues.data() + o.eigenvalues.size()));
  j["num_unobservable"] = o.num_unobservable;
  j["num_weak"] = o.num_weak;
  j["directions"] = o.directions;
  j["theta_deg"] = {{"min", Number(o.theta_min * kRadToDeg)},
                    {"median", Number(o.theta_median * kRadToDeg)},
                    {"max", Number(o.theta_max * kRadToDeg)}};
  j["advice"] = o.advice;
  return j;
}

// Per-axis standard deviations of T's rotation (deg) and of its translation vector (m, in
// `sigma_trans`), from its left-perturbation covariance.
Json PoseSigmas(const Rigid3& T, const Matrix6d& cov, Json* sigma_trans) {
  const Eigen::Matrix3d cov_t = TranslationCovariance(T, cov);
  Json sr = Json::array(), st = Json::array();
  for (int i = 0; i < 3; ++i) {
    sr.push_back(Number(std::sqrt(cov(i, i)) * kRadToDeg));
    st.push_back(Number(std::sqrt(cov_t(i, i))));
  }
  *sigma_trans = st;
  return sr;
}

Json ModelJson(const ModelReport& m) {
  Json j;
  j["status"] = ModelStatusName(m.status);
  if (!m.reason.empty()) j["reason"] = m.reason;
  j["num_measurements"] = m.num_measurements;
  if (m.frames_available > 0) {
    j["frames_used"] = m.frames_used;
    j["frames_available"] = m.frames_available;
    j["frame_selection"] = m.frame_selection;
  }
  if (m.status == ModelStatus::kNotApplicable) return j;
  j["method"] = m.method;
  const EstimationResult& e = m.estimate;
  const bool ok = m.status == ModelStatus::kOk;
  const Rigid3 T = ToCnCnm1(e);
  const Matrix6d cov = ToCnCnm1Covariance(e);
  j["T"] = ok ? MatrixJson(T.ToMatrix()) : Json(nullptr);
  j["cov"] = ok ? MatrixJson(cov) : Json(nullptr);
  const Json nulls = {nullptr, nullptr, nullptr};
  Json st = nulls;
  j["sigma_rot_deg"] = ok ? PoseSigmas(T, cov, &st) : nulls;
  j["sigma_trans_m"] = st;
  j["xi_norm_m"] = ok ? Number(e.xi_norm) : Json(nullptr);
  j["sigma_xi_norm_m"] = {{"estimator", ok ? Number(e.sigma_xi_norm) : Json(nullptr)},
                          {"predicted", Number(m.prediction.sigma_xi_norm)}};
  j["prediction_equation"] = m.prediction.equation;
  j["chi2_per_dof"] = Number(e.chi2_per_dof);
  j["dof"] = e.dof;
  j["iterations"] = e.iterations;
  j["termination"] = e.termination;
  j["rejected"] = e.rejected;
  j["rejected_frames"] = m.rejected_frames;
  if (m.model == ExtrinsicModel::kB && ok) {
    j["T_w_v"] = MatrixJson(e.T_w_v.ToMatrix());
    j["cov_w_v"] = MatrixJson(e.cov_w_v);
  }
  if (!m.odometry.empty()) j["odometry"] = m.odometry;
  if (std::isfinite(m.scale)) {
    j["vo_scale_m_per_unit"] = Number(m.scale);
    j["sigma_vo_scale"] = Number(m.sigma_scale);
  }
  j["observability"] = ObservabilityJson(e.observability);
  const ConsistencyTest& t = m.consistency;
  if (t.evaluated) {
    j["consistency"] = {{"chi2", Number(t.chi2)},          {"dof", t.dof},
                        {"threshold", Number(t.threshold)}, {"alpha", Number(t.alpha)},
                        {"max_variance_factor", Number(t.max_variance_factor)},
                        {"num_rejected", t.num_rejected},   {"passed", t.passed},
                        {"noise_underestimated", t.noise_underestimated}};
  }
  if (!m.diagnosis.empty()) j["diagnosis"] = m.diagnosis;
  j["message"] = e.message;
  return j;
}

Json RigJson(const CalibrationReport& report) {
  const RigReport& rig = report.rig;
  auto name = [&](int i) { return report.cameras.at(i).name; };
  Json j;
  j["reference"] = name(rig.reference_camera);
  j["method"] = rig.method;
  j["conventions"] =
      "T_cam_ref maps points of the reference camera into the camera; cov is 6x6 over "
      "[omega; v] (rad, m) of a left perturbation T = exp(delta) * T_hat of T_cam_ref; "
      "joint_cov stacks the cameras of joint_cov_order, 6 rows each";
  Json cams = Json::array();
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const RigCameraPose& c = rig.cameras[i];
    Json cj;
    cj["name"] = name(static_cast<int>(i));
    cj["connected"] = c.connected;
    cj["via"] = c.via;
    if (c.connected) {
      cj["T_cam_ref"] = MatrixJson(c.T_cam_ref.ToMatrix());
      cj["cov"] = MatrixJson(c.cov);
      Json st;
      cj["sigma_rot_deg"] = PoseSigmas(c.T_cam_ref, c.cov, &st);
      cj["sigma_trans_m"] = st;
    }
    cams.push_back(cj);
  }
  j["cameras"] = cams;
  Json order = Json::array();
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    if (static_cast<int>(i) != rig.reference_camera) order.push_back(name(static_cast<int>(i)));
  }
  j["joint_cov_order"] = order;
  j["joint_cov"] = rig.cov.size() > 0 ? MatrixJson(rig.cov) : Json(nullptr);
  Json covis = Json::array();
  for (int r = 0; r < rig.covisibility.rows(); ++r) {
    Json row = Json::array();
    for (int c = 0; c < rig.covisibility.cols(); ++c) row.push_back(rig.covisibility(r, c));
    covis.push_back(row);
  }
  Json edges = Json::array();
  for (const RigEdgeReport& e : rig.edges) {
    edges.push_back({{"from", name(e.camera_a)},
                     {"to", name(e.camera_b)},
                     {"model", e.model ? Json(ExtrinsicModelName(*e.model)) : Json(nullptr)},
                     {"covisible_frames", e.covisible_frames},
                     {"common_board_frames", e.common_board_frames},
                     {"sigma_t_m", Number(e.sigma_t_m)},
                     {"sigma_rot_deg", Number(e.sigma_rot_deg)},
                     {"predicted_sigma_xi_m", Number(e.predicted_sigma_xi_m)},
                     {"in_tree", e.in_tree},
                     {"attaches", e.attaches}});
  }
  j["graph"] = {{"covisibility", covis}, {"edges", edges}};
  j["joint_adjustment"] = {{"run", rig.joint_run},
                           {"summary", rig.joint_summary},
                           {"rejected_views", rig.joint_rejected_views}};
  Json cycles = Json::array();
  for (const RigCycleReport& c : rig.cycles) {
    Json names = Json::array();
    for (int k : c.cameras) names.push_back(name(k));
    cycles.push_back({{"cameras", names},
                      {"rotation_deg", Number(c.rotation_deg)},
                      {"translation_m", Number(c.translation_m)},
                      {"sigma_rotation_deg", Number(c.sigma_rotation_deg)},
                      {"sigma_translation_m", Number(c.sigma_translation_m)},
                      {"mahalanobis2", Number(c.mahalanobis2)},
                      {"threshold", Number(c.threshold)},
                      {"flagged", c.flagged}});
  }
  j["cycles"] = cycles;
  j["diagnosis"] = rig.diagnosis;
  j["notes"] = rig.notes;
  return j;
}

}  // namespace

std::string ResultsJsonString(const CalibrationReport& report) {
  Json j;
  j["rigcal_results_version"] = 1;
  j["provenance"] = ProvenanceJson(report);
  j["dataset"] = report.dataset;
  // null: no target file, the boards are the observation files' board coordinates.
  j["target"] = report.target_file.empty() ? Json(nullptr) : Json(report.target_file);
  j["conventions"] =
      "T is T_cn_cnm1 (maps points of cam(n-1) into cam(n)); cov is 6x6 over [omega; v] "
      "(rad, m) of a left perturbation T = exp(delta) * T_hat of T_cn_cnm1; sigma_trans_m "
      "are the standard deviations of T's translation vector";
  Json cams = Json::array();
  for (const CameraReport& c : report.cameras) cams.push_back(CameraJson(c));
  j["cameras"] = cams;
  Json pairs = Json::array();
  for (const PairReport& p : report.pairs) {
    Json pj;
    pj["from"] = report.cameras.at(p.camera_a).name;
    pj["to"] = report.cameras.at(p.camera_b).name;
    Json models;
    for (const ModelReport& m : p.models) models[ExtrinsicModelName(m.model)] = ModelJson(m);
    pj["models"] = models;
    pj["recommended"] = p.recommended ? Json(ExtrinsicModelName(*p.recommended)) : Json(nullptr);
    pj["recommendation"] = p.recommendation;
    pj["notes"] = p.notes;
    if (!p.board_copies.empty()) pj["board_copies"] = p.board_copies;
    pairs.push_back(pj);
  }
  j["pairs"] = pairs;
  j["rig"] = RigJson(report);
  const std::vector<std::string> refusals = report.Refusals();
  j["calibration_written"] = refusals.empty();
  j["refusals"] = refusals;
  j["warnings"] = report.warnings;
  // Frame ids come from file names and CSVs: bytes that are not UTF-8 are written as U+FFFD
  // instead of making the whole file fail.
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

namespace {

// Camera i's rostopic: the one --intrinsics' camchain gave, else /<camera folder>/image_raw,
// the folder name with characters a ROS name cannot hold replaced by '_'.
std::string RosTopicOf(const CalibrationReport& report, int i) {
  const std::optional<Camchain>& given = report.options.intrinsics;
  if (given && i < static_cast<int>(given->cameras.size()) && given->cameras[i].rostopic) {
    return *given->cameras[i].rostopic;
  }
  std::string name = report.cameras[i].name;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
  }
  return "/" + name + "/image_raw";
}

}  // namespace

Camchain CamchainFromReport(const CalibrationReport& report) {
  Camchain chain;
  const RigReport& rig = report.rig;
  const int n = static_cast<int>(report.cameras.size());
  for (int i = 0; i < n; ++i) {
    CamchainCamera cc;
    cc.intrinsics = FromCamera(report.cameras[i].camera);
    std::vector<int> overlaps;
    for (int j = 0; j < rig.covisibility.rows() && j < n; ++j) {
      if (j != i && rig.covisibility(i, j) > 0) overlaps.push_back(j);
    }
    cc.cam_overlaps = overlaps;
    cc.rostopic = RosTopicOf(report, i);
    chain.cameras.push_back(cc);
  }
  if (rig.cameras.size() != report.cameras.size()) {
    // A report without its rig (assembled by hand): the consecutive pairs' recommendations.
    for (const PairReport& p : report.pairs) {
      const ModelReport* m = p.Recommended();
      if (m != nullptr && p.camera_b == p.camera_a + 1) {
        chain.cameras.at(p.camera_b).T_cn_cnm1 = ToCnCnm1(m->estimate);
      }
    }
    return chain;
  }
  // Kalibr's chained form: T_cn_cnm1 = T_cn_ref * T_cnm1_ref^-1 (the reference is cam0).
  for (int i = 1; i < n; ++i) chain.cameras[i].T_cn_cnm1 = RigTransform(report, i, i - 1);
  return chain;
}

std::string StereoFileString(const CalibrationReport& report, int pair_index) {
  const PairReport& p = report.pairs.at(pair_index);
  const ModelReport* m = p.Recommended();
  // With three or more cameras the pair's transform is the rig's (joint) one.
  const bool from_rig = report.cameras.size() >= 3;
  const std::optional<Rigid3> rig_T = RigTransform(report, p.camera_b, p.camera_a);
  RIGCAL_CHECK(from_rig ? rig_T.has_value() : m != nullptr)
      << "pair " << pair_index << " has no calibration";
  const Rigid3 T = from_rig ? *rig_T : ToCnCnm1(m->estimate);
  const Camera& a = report.cameras.at(p.camera_a).camera;
  const Camera& b = report.cameras.at(p.camera_b).camera;
  // cv::FileStorage's YAML layout, written by hand so that the report module
  // needs no OpenCV; cv::FileStorage reads it back (tested).
  std::string out = "%YAML:1.0\n---\n";
  char buf[128];
  auto matrix = [&](const std::string& name, const Eigen::MatrixXd& mat) {
    out += name + ": !!opencv-matrix\n   rows: " + std::to_string(mat.rows()) +
           "\n   cols: " + std::to_string(mat.cols()) + "\n   dt: d\n   data: [ ";
    for (int r = 0; r < mat.rows(); ++r) {
      for (int c = 0; c < mat.cols(); ++c) {
        std::snprintf(buf, sizeof(buf), "%.17g", mat(r, c));
        out += buf;
        if (r + 1 < mat.rows() || c + 1 < mat.cols()) out += ", ";
      }
    }
    out += " ]\n";
  };
  auto K = [](const Camera& cam) {
    Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
    k(0, 0) = cam.fx();
    k(1, 1) = cam.fy();
    k(0, 2) = cam.cx();
    k(1, 2) = cam.cy();
    return k;
  };
  auto D = [](const Camera& cam) {
    const std::vector<double> d = cam.DistortionCoeffs();
    return Eigen::MatrixXd(Eigen::Map<const Eigen::MatrixXd>(d.data(), 1, d.size()));
  };
  out += "image_width: " + std::to_string(a.width) + "\nimage_height: " +
         std::to_string(a.height) + "\n";
  out += std::string("camera_model_1: ") + CameraModelName(a.model_id) + "\n";
  out += std::string("camera_model_2: ") + CameraModelName(b.model_id) + "\n";
  matrix("K1", K(a));
  matrix("D1", D(a));
  matrix("K2", K(b));
  matrix("D2", D(b));
  matrix("R", T.RotationMatrix());
  matrix("T", T.translation);
  out += std::string("model: ") + (from_rig ? std::string("rig") : std::string(ExtrinsicModelName(m->model))) + "\n";
  return out;
}

}  // namespace rigcal
