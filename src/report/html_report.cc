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
    // No board: the motions come from monocular visual odometry; no corner plots.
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
    return h;
  }
  h += Format(". Reprojection RMS %.3f px over %d corners in %d frames.</p>\n",
              c.reprojection_rms_px, c.num_corners, c.num_frames_used);
  if (!c.rejected_frames.empty()) {
    h += "<p>Rejected frames:</p><ul>";
    for (const auto& r : c.rejected_frames) h += "<li>" + Escape(r) + "</li>";
    h += "</ul>\n";
  }
  PlotStyle scatter{420, 420, "Reprojection residuals " + c.name, "du (px)", "dv (px)"};
  PlotStyle heat{560, std::max(200, 560 * c.camera.height / std::max(1, c.camera.width)),
                 "Corner coverage " + c.name, "u (px)", "v (px, down)"};
  h += "<div class=\"plots\">" + Img(ScatterPlotPng(c.residuals, scatter), scatter.title) +
       Img(HeatMapPng(c.corner_pixels, c.camera.width, c.camera.height, 32, heat), heat.title) +
       "</div>\n";
  return h;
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
    const char* eq = m.model == 'A' ? "AX=B" : m.model == 'B' ? "AX=YB" : "AX=XB";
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
    h += Format("<tr%s><td>%c (%s)</td><td%s>%s</td>",
                p.recommended == m.model ? " class=\"rec\"" : "", m.model, eq,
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
      labels.push_back(std::string("Model ") + m.model);
      sigmas[0].push_back(f.sigma_xi_est_mm);
      sigmas[1].push_back(f.sigma_xi_pred_mm);
    }
    if (m.model == 'C') {
      for (double t : m.theta) theta_deg.push_back(t * internal::kRadToDeg);
    }
  }
  h += "</table>\n";
  if (!p.board_copies.empty()) h += "<p class=\"note\">Board copies " + Escape(p.board_copies) + ".</p>\n";
  h += "<p class=\"rec\">";
  h += p.recommended ? Format("Recommended: Model %c. ", p.recommended)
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
    h += Img(HistogramPng(theta_deg, 0.0, 180.0, 36, hist), hist.title);
  }
  return h + "</div>\n";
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
       "<br>Target: " + Escape(report.target_file) + "</p>\n";
  h += Format("<p>Times: detection %.2f s, intrinsics %.2f s, extrinsics %.2f s.</p>\n",
              report.times.detection_s, report.times.intrinsics_s, report.times.extrinsics_s);
  h += "<h2>Cameras</h2>\n";
  for (const CameraReport& c : report.cameras) h += CameraSection(c);
  h += "<h2>Extrinsics: the three geometric models</h2>\n"
       "<p>Model A (AX=B) uses frames where both cameras see one board; Model B (AX=YB) each "
       "camera's own board with the board-to-board transform as a second unknown; Model C "
       "(AX=XB) each camera's relative motions. &sigma;|&xi;| estimator is from the "
       "maximum-likelihood covariance; Table I is the paper's first-order closed form on the "
       "same data, which omits correlations.</p>\n";
  for (const PairReport& p : report.pairs) h += PairSection(report, p);
  if (!report.warnings.empty()) {
    h += "<h2>Warnings</h2><ul>";
    for (const auto& w : report.warnings) h += "<li>" + Escape(w) + "</li>";
    h += "</ul>\n";
  }
  return h + "</body></html>\n";
}

}  // namespace rigcal
