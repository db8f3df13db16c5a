#include "rigcal/report/html_report.h"

#include <algorithm>
#include <cmath>

#include "format_util.h"
#include "rigcal/report/plots.h"

namespace rigcal {
namespace {

using internal::Format;
using internal::Num;

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Img(const std::string& png, const std::string& alt) {
  return "<img alt=\"" + Escape(alt) + "\" src=\"data:image/png;base64," + Base64Encode(png) +
         "\">";
}

// Reprojection RMS of every frame's board pose, in frame order: a frame that does not fit
// (a blurred image, a mis-detection, a moved board) stands out, and the ones the calibration
// left out are red. Empty when the camera has no board poses.
std::string FrameErrorPlot(const CameraReport& c) {
  if (c.frame_rms_px.empty()) return "";
  LineSeries used{"used", {}, {}, 0, 1, true, false};
  LineSeries left_out{"left out", {}, {}, 3, 1, true, false};
  for (size_t i = 0; i < c.frame_rms_px.size(); ++i) {
    LineSeries& s = c.frame_usable[i] ? used : left_out;
    s.x.push_back(static_cast<double>(i));
    s.y.push_back(c.frame_rms_px[i]);
  }
  LinePanel panel;
  // Frame ids come from file names (any bytes, PLplot escapes): in the HTML caption, not the PNG.
  panel.x_label = "frame (index in frame order)";
  panel.y_label = "RMS (px)";
  panel.x_min = -0.5;
  panel.x_max = c.frame_rms_px.size() - 0.5;
  if (!used.x.empty()) panel.series.push_back(used);
  if (!left_out.x.empty()) panel.series.push_back(left_out);
  PlotStyle style{560, 360, "Reprojection RMS per frame " + c.name, "", ""};
  return "<figure>" + Img(LinePlotPng({panel}, style), style.title) + "<figcaption>frames " +
         Escape(c.frame_ids.front()) + " .. " + Escape(c.frame_ids.back()) +
         "</figcaption></figure>";
}

// A visual-odometry camera: the features it tracked from frame to frame (keyframes and frames
// it could not localise marked), each localised frame's reprojection RMS in the final
// adjustment (a frame the odometry fits badly stands out), and its trajectory seen from above
// (x right, z forward, in the odometry's units). Empty without per-frame figures.
std::string VisualOdometryPlots(const CameraReport& c) {
  const VisualOdometryReport& vo = c.vo;
  if (vo.tracked_features.empty()) return "";
  LineSeries tracked{"tracked", {}, {}, 0, 1, false, true};
  LineSeries keyframes{"keyframe", {}, {}, 2, 1, true, false};
  LineSeries lost{"not localised", {}, {}, 3, 1, true, false};
  for (size_t f = 0; f < vo.tracked_features.size(); ++f) {
    const double x = static_cast<double>(f), y = vo.tracked_features[f];
    tracked.x.push_back(x);
    tracked.y.push_back(y);
    if (f < vo.keyframe.size() && vo.keyframe[f]) keyframes.x.push_back(x), keyframes.y.push_back(y);
    if (f < vo.localised.size() && !vo.localised[f]) lost.x.push_back(x), lost.y.push_back(y);
  }
  LinePanel tracks;
  tracks.x_label = "frame";
  tracks.y_label = "features";
  tracks.series = {tracked};
  if (!keyframes.x.empty()) tracks.series.push_back(keyframes);
  if (!lost.x.empty()) tracks.series.push_back(lost);
  PlotStyle tracks_style{560, 360, "Features tracked per frame " + c.name, "", ""};
  std::string h = Img(LinePlotPng({tracks}, tracks_style), tracks_style.title);
  LineSeries residual{"reprojection RMS", {}, {}, 0, 1, true, true};
  for (size_t f = 0; f < vo.reprojection_rms_px.size(); ++f) {
    if (vo.reprojection_rms_px[f] < 0.0) continue;  // not localised
    residual.x.push_back(static_cast<double>(f));
    residual.y.push_back(vo.reprojection_rms_px[f]);
  }
  if (!residual.x.empty()) {
    LinePanel residuals;
    residuals.x_label = "frame";
    residuals.y_label = "RMS (px)";
    residuals.series = {residual};
    PlotStyle style{560, 360, "Visual-odometry reprojection residuals " + c.name, "", ""};
    h += Img(LinePlotPng({residuals}, style), style.title);
  }
  if (vo.centres.size() >= 2) {
    LineSeries path{"camera centre", {}, {}, 0, 1, true, true};
    for (const Eigen::Vector3d& p : vo.centres) path.x.push_back(p.x()), path.y.push_back(p.z());
    LineSeries start{"first frame", {path.x.front()}, {path.y.front()}, 2, 1, true, false};
    LinePanel top;
    top.x_label = "x (VO units)";
    top.y_label = "z (VO units)";
    top.series = {path, start};
    PlotStyle top_style{560, 360, "Visual-odometry trajectory " + c.name + " (from above)", "", ""};
    h += Img(LinePlotPng({top}, top_style), top_style.title);
  }
  return h;
}

// `--models auto`: every candidate's training and held-out RMS and its verdict.
std::string ModelSelectionTable(const CameraReport& c) {
  if (!c.model_selection) return "";
  const ModelSelectionResult& m = *c.model_selection;
  std::string h = "<p>Camera model chosen by <code>--models auto</code>: " + Escape(m.summary) +
                  ".</p>\n";
  if (!m.cross_validated) return h;
  h += "<table><tr><th>candidate</th><th>parameters</th><th>training RMS (px)</th>"
       "<th>held-out RMS (px)</th><th>verdict</th></tr>\n";
  for (const ModelCandidateResult& r : m.candidates) {
    h += "<tr><td>" + Escape(CameraModelName(r.model)) + "</td><td>" +
         std::to_string(r.num_params) + "</td><td>" +
         (r.rms_px >= 0 ? Format("%.4f", r.rms_px) : std::string("-")) + "</td><td>" +
         (r.heldout_rms_px >= 0 ? Format("%.4f", r.heldout_rms_px) : std::string("-")) +
         "</td><td>" + Escape(r.verdict) + "</td></tr>\n";
  }
  return h + "</table>\n";
}

// What shows an under-fitted lens: the radial component of the residuals against the
// distance from the principal point (with its mean in 10 bins), and the mean residual
// vector over the image.
std::string LensResidualPlots(const CameraReport& c) {
  if (c.residuals.empty() || c.residuals.size() != c.residual_pixels.size()) return "";
  LineSeries points{"corners", {}, {}, 0, 1, true, false};
  std::vector<std::pair<double, double>> by_radius;
  for (size_t i = 0; i < c.residuals.size(); ++i) {
    const Eigen::Vector2d d = c.residual_pixels[i] - Eigen::Vector2d(c.camera.cx(), c.camera.cy());
    const double r = d.norm();
    if (r < 1e-6) continue;
    by_radius.emplace_back(r, c.residuals[i].dot(d) / r);
  }
  std::sort(by_radius.begin(), by_radius.end());
  for (const auto& [r, e] : by_radius) {
    points.x.push_back(r);
    points.y.push_back(e);
  }
  LineSeries mean{"mean of 10 bins", {}, {}, 3, 1, true, true};
  for (int b = 0; b < 10 && by_radius.size() >= 10; ++b) {
    const size_t lo = by_radius.size() * b / 10, hi = by_radius.size() * (b + 1) / 10;
    double sr = 0.0, se = 0.0;
    for (size_t i = lo; i < hi; ++i) {
      sr += by_radius[i].first;
      se += by_radius[i].second;
    }
    mean.x.push_back(sr / (hi - lo));
    mean.y.push_back(se / (hi - lo));
  }
  LinePanel radial;
  radial.x_label = "distance from the principal point (px)";
  radial.y_label = "radial residual (px, outward +)";
  radial.series = {points, mean};
  PlotStyle radial_style{560, 360, "Radial residual vs radius " + c.name, "", ""};
  const int cell = std::max(16, std::max(c.camera.width, c.camera.height) / 16);
  PlotStyle field_style{560, std::max(200, 560 * c.camera.height / std::max(1, c.camera.width)),
                        "Mean residual per cell " + c.name, "u (px)", "v (px, down)"};
  double scale = 1.0;
  const std::string field = ResidualFieldPng(c.residual_pixels, c.residuals, c.camera.width,
                                             c.camera.height, cell, field_style, &scale);
  return Img(LinePlotPng({radial}, radial_style), radial_style.title) + "<figure>" +
         Img(field, field_style.title) +
         Format("<figcaption>arrows: mean residual of each %d px cell, 1 px of residual drawn "
                "%.3g px long (clipped at 1.5 cells)</figcaption></figure>",
                cell, scale);
}

std::string CameraSection(const CameraReport& c) {
  std::string h = "<h3>" + Escape(c.name) + "</h3>\n<p>" +
                  Escape(CameraModelName(c.camera.model_id)) + " " +
                  std::to_string(c.camera.width) + "x" + std::to_string(c.camera.height) +
                  ", intrinsics " + (c.intrinsics_given ? "given" : "calibrated") + ": ";
  const IntrinsicsStatus q = c.intrinsics.status;
  if (!c.intrinsics_given) {
    const bool bad = q == IntrinsicsStatus::kUnobservable || q == IntrinsicsStatus::kFailed;
    std::string why;
    for (const std::string& r : c.intrinsics.reasons) why += (why.empty() ? "" : "; ") + r;
    if (!c.intrinsics.advice.empty()) why += " \u2014 " + c.intrinsics.advice;
    h += std::string("<span class=\"") + (q == IntrinsicsStatus::kOk ? "ok" : bad ? "bad" : "weak") +
         "\">status " + IntrinsicsStatusName(q) + "</span>" + (why.empty() ? "" : ": " + Escape(why)) +
         "</p>\n<p>";
  }
  const std::string names = CameraModelParamsInfo(c.camera.model_id);
  h += Escape(names) + " = ";
  for (size_t i = 0; i < c.camera.params.size(); ++i) {
    h += Format(i < 4 ? "%.3f" : "%.6g", c.camera.params[i]);
    if (i < c.params_sigma.size()) h += Format(" &plusmn; %.2g", c.params_sigma[i]);
    h += i + 1 < c.camera.params.size() ? ", " : "";
  }
  if (c.odometry == "visual") {
    // No board: the motions come from monocular visual odometry; its plots, no corner plots.
    const VoTrackStats& t = c.vo.stats;
    h += ". Sees no board: its motions come from monocular visual odometry, status " +
         Escape(c.vo.status) + ": ";
    h += Format("%d of %d frames localised, %d keyframes, %d map points, features tracked per "
                "frame median %.0f (min %d), reprojection RMS %.3f px, ",
                t.frames_localised, t.frames_total, t.keyframes, t.map_points,
                t.median_tracked_features, t.min_tracked_features, t.reprojection_rms_px);
    h += "initialised on frames " + Escape(t.init_from) + "&ndash;" + Escape(t.init_to) +
         Format(" (parallax %.1f&deg;).</p>\n", t.init_parallax_deg);
    if (c.vo.status != "ok") h += "<p>" + Escape(c.vo.message) + "</p>\n";
    const std::string plots = VisualOdometryPlots(c);
    if (!plots.empty()) h += "<div class=\"plots\">" + plots + "</div>\n";
    return h;
  }
  h += Format(". Reprojection RMS %.3f px over %d corners in %d frames.</p>\n",
              c.reprojection_rms_px, c.num_corners, c.num_frames_used);
  if (!c.rejected_frames.empty()) {
    h += "<p>Rejected frames:</p><ul>";
    for (const auto& r : c.rejected_frames) h += "<li>" + Escape(r) + "</li>";
    h += "</ul>\n";
  }
  h += ModelSelectionTable(c);
  if (!c.radial_structure.empty()) {
    h += "<p class=\"weak\">Warning: " + Escape(c.radial_structure) + "</p>\n";
  }
  PlotStyle scatter{420, 420, "Reprojection residuals " + c.name, "du (px)", "dv (px)"};
  PlotStyle heat{560, std::max(200, 560 * c.camera.height / std::max(1, c.camera.width)),
                 "Corner coverage " + c.name, "u (px)", "v (px, down)"};
  h += "<div class=\"plots\">" + Img(ScatterPlotPng(c.residuals, scatter), scatter.title) +
       Img(HeatMapPng(c.corner_pixels, c.camera.width, c.camera.height, 32, heat), heat.title) +
       FrameErrorPlot(c) + LensResidualPlots(c) + "</div>\n";
  return h;
}

// Bins of the theta histogram for the data: from 0 to a round number above the largest
// rotation (video-rate motions are all a few degrees; hand-held views reach 90 and more),
// in steps of 1, 2, 5, 10 or 20 degrees, 6 to 30 bins.
struct ThetaBins {
  double hi = 180.0;
  int count = 36;
};
ThetaBins BinsFor(const std::vector<double>& theta_deg) {
  double largest = 0.0;
  for (double t : theta_deg) {
    if (std::isfinite(t)) largest = std::max(largest, t);
  }
  for (double step : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0}) {
    const int count = std::max(6, static_cast<int>(std::floor(largest / step)) + 1);
    if (count <= 30 || step == 20.0) return {count * step, count};
  }
  return {};
}

std::string PairSection(const CalibrationReport& report, const PairReport& p) {
  const std::string a = report.cameras.at(p.camera_a).name;
  const std::string b = report.cameras.at(p.camera_b).name;
  std::string h = "<h3>" + Escape(a) + " &rarr; " + Escape(b) + "</h3>\n";
  h += "<p>T_" + Escape(b) + "_" + Escape(a) + " maps " + Escape(a) + " points into " +
       Escape(b) + ". Millimetres and degrees.</p>\n";
  h += "<table><tr><th>model</th><th>status</th><th>t (mm)</th><th>|t| (mm)</th>"
       "<th>rotation (deg)</th><th>&sigma; t (mm)</th><th>&sigma; rot (deg)</th>"
       "<th>&sigma;|&xi;| estimator (mm)</th><th>&sigma;|&xi;| Table I (mm)</th>"
       "<th>&chi;&sup2;/dof</th><th>n</th><th>diagnosis</th></tr>\n";
  std::vector<std::string> labels;
  std::vector<std::vector<double>> sigmas(2);
  std::vector<double> theta_deg;
  for (const ModelReport& m : p.models) {
    const internal::ModelFigures f = internal::FiguresOf(m);
    const bool ok = m.status == ModelStatus::kOk;
    const char* eq = ExtrinsicModelEquation(m.model);
    std::string diag = m.reason;
    for (size_t k = 1; k < m.diagnosis.size(); ++k) {
      diag += (diag.empty() ? "" : "; ") + std::string("cause ") + std::to_string(k + 1) + ": " +
              m.diagnosis[k];
    }
    for (const auto& d : m.estimate.observability.directions) diag += (diag.empty() ? "" : "; ") + d;
    if (!m.estimate.observability.advice.empty() && m.status != ModelStatus::kOk) {
      diag += " \u2014 " + m.estimate.observability.advice;
    }
    if (std::isfinite(m.scale)) {
      diag += (diag.empty() ? "" : "; ") +
              Format("visual odometry scale %.6f m per unit (sigma %.2g)", m.scale, m.sigma_scale);
    }
    if (!m.rejected_frames.empty()) {
      diag += (diag.empty() ? "" : "; ") + std::string("rejected ") +
              std::to_string(m.rejected_frames.size()) + " frame(s):";
      for (const std::string& r : m.rejected_frames) diag += " " + r + ";";
    }
    const bool bad = m.status == ModelStatus::kInconsistent ||
                     m.status == ModelStatus::kUnobservable || m.status == ModelStatus::kFailed;
    h += Format("<tr%s><td>%s (%s)</td><td%s>%s</td>",
                p.recommended == m.model ? " class=\"rec\"" : "", ExtrinsicModelName(m.model), eq,
                bad ? " class=\"bad\"" : "", ModelStatusName(m.status));
    h += ok ? Format("<td>%.3f %.3f %.3f</td>", f.t_mm.x(), f.t_mm.y(), f.t_mm.z()) : "<td>-</td>";
    h += "<td>" + Num(f.xi_mm) + "</td><td>" + Num(f.angle_deg, "%.4f") + "</td>";
    h += ok ? Format("<td>%.3f %.3f %.3f</td><td>%.4f %.4f %.4f</td>", f.sigma_t_mm.x(),
                     f.sigma_t_mm.y(), f.sigma_t_mm.z(), f.sigma_rot_deg.x(), f.sigma_rot_deg.y(),
                     f.sigma_rot_deg.z())
            : "<td>-</td><td>-</td>";
    h += "<td>" + Num(f.sigma_xi_est_mm, "%.4f") + "</td><td>" + Num(f.sigma_xi_pred_mm, "%.4f") +
         "</td><td>" + Num(f.chi2_per_dof, "%.2f") + "</td><td>" +
         std::to_string(m.num_measurements) + "</td><td>" + Escape(diag) + "</td></tr>\n";
    if (m.status != ModelStatus::kNotApplicable) {
      labels.push_back(std::string("Model ") + ExtrinsicModelName(m.model));
      sigmas[0].push_back(f.sigma_xi_est_mm);
      sigmas[1].push_back(f.sigma_xi_pred_mm);
    }
    if (m.model == ExtrinsicModel::kC) {
      for (double t : m.theta) theta_deg.push_back(t * internal::kRadToDeg);
    }
  }
  h += "</table>\n";
  if (!p.board_copies.empty()) h += "<p class=\"note\">Board copies " + Escape(p.board_copies) + ".</p>\n";
  h += "<p class=\"rec\">";
  h += p.recommended ? Format("Recommended: Model %s. ", ExtrinsicModelName(*p.recommended))
                     : std::string("No model can be recommended. ");
  h += Escape(p.recommendation) + "</p>\n";
  for (const auto& n : p.notes) h += "<p class=\"note\">" + Escape(n) + "</p>\n";
  h += "<div class=\"plots\">";
  if (!labels.empty()) {
    PlotStyle bars{520, 360, "sigma of |xi|: estimator vs Table I", "", "mm"};
    h += Img(GroupedBarsPng(labels, {"estimator covariance", "Table I prediction"}, sigmas, bars),
             bars.title);
  }
  if (!theta_deg.empty()) {
    PlotStyle hist{520, 360, "Rotation magnitude of the motions (Model C)", "theta (deg)", "motions"};
    const ThetaBins bins = BinsFor(theta_deg);
    h += Img(HistogramPng(theta_deg, 0.0, bins.hi, bins.count, hist), hist.title);
  }
  return h + "</div>\n";
}

// Camera positions and viewing directions of the rig in one plane of the reference camera's
// frame (axes u, v: 0 = x, 1 = y, 2 = z), as inline SVG.
std::string RigViewSvg(const CalibrationReport& report, int u, int v, bool v_up,
                       const std::string& title) {
  const RigReport& rig = report.rig;
  std::vector<int> shown;
  std::vector<Eigen::Vector3d> pos, dir;
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    if (!rig.cameras[i].connected) continue;
    const Rigid3 T_ref_cam = rig.cameras[i].T_cam_ref.Inverse();
    shown.push_back(static_cast<int>(i));
    pos.push_back(T_ref_cam.translation);
    dir.push_back(T_ref_cam.RotationMatrix().col(2));
  }
  double extent = 0.05;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const Eigen::Vector3d& p : pos) centre += Eigen::Vector2d(p[u], p[v]) / pos.size();
  for (const Eigen::Vector3d& p : pos) {
    extent = std::max(extent, (Eigen::Vector2d(p[u], p[v]) - centre).cwiseAbs().maxCoeff());
  }
  const double size = 360, half = size / 2, scale = 0.45 * half / extent, arrow = 0.4 * half;
  const double flip = v_up ? -1.0 : 1.0;
  const char* names = "xyz";
  std::string h = Format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                         "style=\"border:1px solid #ddd;margin:4px;font:12px sans-serif\">",
                         size, size + 20);
  h += "<text x=\"6\" y=\"16\" font-weight=\"bold\">" + Escape(title) + "</text>";
  h += Format("<text x=\"6\" y=\"%.0f\">%c right, %c %s; %.0f mm per grid square</text>",
              size + 14, names[u], names[v], v_up ? "up" : "down", 1e3 * extent / 2);
  for (int g = -2; g <= 2; ++g) {  // grid: extent / 2 per square
    const double o = half + g * scale * extent / 2;
    h += Format("<line x1=\"%.1f\" y1=\"24\" x2=\"%.1f\" y2=\"%.0f\" stroke=\"#eee\"/>", o, o, size);
    h += Format("<line x1=\"0\" y1=\"%.1f\" x2=\"%.0f\" y2=\"%.1f\" stroke=\"#eee\"/>", o, size, o);
  }
  std::vector<Eigen::Vector4d> placed;
  for (size_t k = 0; k < shown.size(); ++k) {
    const double x = half + scale * (pos[k][u] - centre.x());
    const double y = half + flip * scale * (pos[k][v] - centre.y());
    const double dx = arrow * dir[k][u], dy = flip * arrow * dir[k][v];
    const double s_pos = internal::FiguresOf(rig.cameras[shown[k]]).sigma_position_mm;
    const char* colour = shown[k] == rig.reference_camera ? "#b00000" : "#1f4e9a";
    h += Format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                "stroke-width=\"2\"/><circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"%s\"/>",
                x, y, x + dx, y + dy, colour, x, y, colour);
    // The label centred above its camera, moved up a line at a time until it clears the
    // labels placed before (cameras that coincide in this view stay readable).
    const std::string label =
        report.cameras[shown[k]].name +
        (shown[k] == rig.reference_camera ? std::string(" (ref)") : Format(" s %.3f mm", s_pos));
    const double width = 6.5 * label.size();
    const double lx = std::clamp(x, width / 2 + 2, size - width / 2 - 2);
    double ly = y - 8;
    for (bool clash = true; clash;) {
      clash = false;
      for (const Eigen::Vector4d& b : placed) {  // x0, x1, y0, y1
        if (lx + width / 2 > b[0] && lx - width / 2 < b[1] && ly > b[2] && ly - 12 < b[3]) {
          clash = true;
          ly = b[2] - 1;
        }
      }
    }
    placed.emplace_back(lx - width / 2, lx + width / 2, ly - 12, ly);
    h += Format("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", lx, ly) +
         Escape(report.cameras[shown[k]].name) +
         (shown[k] == rig.reference_camera ? std::string(" (ref)")
                                           : Format(" &#963; %.3f mm", s_pos)) +
         "</text>";
  }
  return h + "</svg>";
}

std::string RigSection(const CalibrationReport& report) {
  const RigReport& rig = report.rig;
  const int n = static_cast<int>(report.cameras.size());
  auto name = [&](int i) { return Escape(report.cameras.at(i).name); };
  std::string h = "<h2 id=\"rig\">Rig</h2>\n<p>Reference camera " + name(rig.reference_camera) +
                  "; " + Escape(rig.method) + ".</p>\n";
  if (!rig.joint_summary.empty()) {
    h += "<p>Joint adjustment: " + Escape(rig.joint_summary) + ".</p>\n";
  }
  for (const std::string& d : rig.diagnosis) h += "<p class=\"note\">" + Escape(d) + "</p>\n";
  for (const std::string& note : rig.notes) h += "<p class=\"note\">" + Escape(note) + "</p>\n";
  h += "<div>" + RigViewSvg(report, 0, 2, true, "Top view (reference x-z plane)") +
       RigViewSvg(report, 2, 1, false, "Side view (reference z-y plane)") + "</div>\n";
  h += "<table><tr><th>camera</th><th>position in ref [x y z] mm</th><th>&#963; position "
       "mm</th><th>&#963; rotation deg</th><th>via</th></tr>\n";
  for (int i = 0; i < n; ++i) {
    const RigCameraPose& c = rig.cameras[i];
    if (!c.connected) {
      h += "<tr><td>" + name(i) + "</td><td class=\"bad\" colspan=\"4\">not connected</td></tr>\n";
      continue;
    }
    const internal::RigCameraFigures f = internal::FiguresOf(c);
    h += "<tr><td>" + name(i) +
         Format("</td><td>[%.2f %.2f %.2f]</td><td>%s</td><td>%s</td><td>", f.position_mm.x(),
                f.position_mm.y(), f.position_mm.z(), Num(f.sigma_position_mm, "%.4f").c_str(),
                Num(f.sigma_rot_deg, "%.5f").c_str()) +
         Escape(c.via) + "</td></tr>\n";
  }
  h += "</table>\n<h3>Co-visibility (frames in which both cameras see a common board)</h3>\n<table><tr><th></th>";
  for (int j = 0; j < n; ++j) h += "<th>" + name(j) + "</th>";
  h += "</tr>\n";
  int most = 1;
  for (int i = 0; i < rig.covisibility.rows(); ++i) most = std::max(most, rig.covisibility(i, i));
  for (int i = 0; i < rig.covisibility.rows(); ++i) {
    h += "<tr><th>" + name(i) + "</th>";
    for (int j = 0; j < rig.covisibility.cols(); ++j) {
      const int c = rig.covisibility(i, j);
      const int shade = 255 - static_cast<int>(120.0 * c / most);
      h += Format("<td style=\"background:rgb(%d,%d,255);text-align:right\">%d</td>", shade, shade, c);
    }
    h += "</tr>\n";
  }
  h += "</table>\n<h3>Camera graph</h3>\n<p>One edge per estimated pair, weighted by its "
       "recommended model's s<sub>t</sub> = sqrt(trace Cov(t)); the spanning tree of the lowest "
       "weights initialises the rig; an edge that joins parts without a common board view "
       "enters the solution directly.</p>\n<table><tr><th>pair</th><th>frames both see a "
       "board</th><th>common board</th><th>model</th><th>s<sub>t</sub> mm</th><th>&#963; rot "
       "deg</th><th>Table I &#963;|&#958;| mm</th><th>tree</th><th>joins parts</th></tr>\n";
  for (const RigEdgeReport& e : rig.edges) {
    h += "<tr><td>" + name(e.camera_a) + " &ndash; " + name(e.camera_b) +
         Format("</td><td>%d</td><td>%d</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s"
                "</td><td>%s</td></tr>\n",
                e.covisible_frames, e.common_board_frames,
                e.model ? ExtrinsicModelName(*e.model) : "none",
                Num(1e3 * e.sigma_t_m, "%.4f").c_str(), Num(e.sigma_rot_deg, "%.5f").c_str(),
                Num(1e3 * e.predicted_sigma_xi_m, "%.4f").c_str(), e.in_tree ? "yes" : "",
                e.attaches ? "yes" : "");
  }
  h += "</table>\n";
  if (!rig.cycles.empty()) {
    h += "<h3>Cycle checks</h3>\n<p>The pairs' own estimates composed around each cycle of the "
         "graph; d&sup2; = &#948;<sup>T</sup> Cov<sup>-1</sup> &#948; is chi-square with 6 "
         "degrees of freedom when every edge is right (edges taken as independent). A cycle "
         "beyond the 3-sigma level points at a bad edge.</p>\n<table><tr><th>cycle</th><th>rot "
         "deg</th><th>trans mm</th><th>&#963; rot deg</th><th>&#963; trans mm</th><th>d&sup2;</th>"
         "<th>3-sigma level</th><th>verdict</th></tr>\n";
    for (const RigCycleReport& c : rig.cycles) {
      std::string path;
      for (int k : c.cameras) path += name(k) + " &rarr; ";
      path += name(c.cameras.front());
      h += "<tr><td>" + path +
           Format("</td><td>%.4f</td><td>%.3f</td><td>%.4f</td><td>%.3f</td><td>%.2f</td><td>%.2f"
                  "</td>",
                  c.rotation_deg, 1e3 * c.translation_m, c.sigma_rotation_deg,
                  1e3 * c.sigma_translation_m, c.mahalanobis2, c.threshold) +
           (c.flagged ? "<td class=\"bad\">beyond 3 sigma</td>" : "<td>consistent</td>") +
           "</tr>\n";
    }
    h += "</table>\n";
  }
  return h;
}

}  // namespace

std::string Base64Encode(const std::string& bytes) {
  static const char* kTable = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {kTable[(v >> 18) & 63], kTable[(v >> 12) & 63], kTable[(v >> 6) & 63], kTable[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {kTable[(v >> 18) & 63], kTable[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += {kTable[(v >> 18) & 63], kTable[(v >> 12) & 63], kTable[(v >> 6) & 63], '='};
  }
  return out;
}

std::string HtmlReportString(const CalibrationReport& report) {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<title>rigcal calibration report</title><style>"
      "body{font-family:sans-serif;margin:2em;max-width:1300px}"
      "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #bbb;padding:3px 6px}"
      "tr.rec{background:#e8f4e8}p.rec{font-weight:bold}p.note{color:#8a4b00}"
      ".plots img{margin:4px;border:1px solid #ddd}"
      "td.bad,span.bad{color:#b00000;font-weight:bold}span.weak{color:#a06000;font-weight:bold}"
      "div.banner{background:#b00000;color:#fff;padding:0.8em 1.2em;font-size:110%}"
      "div.banner li{margin:0.3em 0}</style></head><body>\n";
  const std::vector<std::string> refusals = report.Refusals();
  if (!refusals.empty()) {
    h += "<div class=\"banner\" id=\"refused\"><b>No calibration was written</b> (exit status "
         "3): the data do not determine a calibration that can be trusted.<ul>";
    for (const std::string& r : refusals) h += "<li>" + Escape(r) + "</li>";
    h += "</ul></div>\n";
  }
  h += "<h1>rigcal calibration report</h1>\n<p>Dataset: " + Escape(report.dataset) +
       "<br>Target: " +
       (report.target_file.empty() ? std::string("the observation files' board coordinates")
                                   : Escape(report.target_file)) +
       "</p>\n";
  h += Format("<p>Times: detection %.2f s, intrinsics %.2f s, extrinsics %.2f s.</p>\n",
              report.times.detection_s, report.times.intrinsics_s, report.times.extrinsics_s);
  h += "<h2>Cameras</h2>\n";
  for (const CameraReport& c : report.cameras) h += CameraSection(c);
  if (report.pairs.empty()) {
    h += "<p>One camera: an intrinsics calibration, no extrinsics.</p>\n";
  } else {
    h += "<h2>Extrinsics: the three geometric models</h2>\n"
       "<p>Model A (AX=B) uses frames where both cameras see one board; Model B (AX=YB) each "
       "camera's own board with the board-to-board transform as a second unknown; Model C "
       "(AX=XB) each camera's relative motions. &sigma;|&xi;| estimator is from the "
       "maximum-likelihood covariance; Table I is the paper's first-order closed form on the "
       "same data, which omits correlations.</p>\n";
  }
  for (const PairReport& p : report.pairs) h += PairSection(report, p);
  if (report.cameras.size() >= 3) h += RigSection(report);
  if (!report.warnings.empty()) {
    h += "<h2>Warnings</h2><ul>";
    for (const auto& w : report.warnings) h += "<li>" + Escape(w) + "</li>";
    h += "</ul>\n";
  }
  return h + "</body></html>\n";
}

}  // namespace rigcal
