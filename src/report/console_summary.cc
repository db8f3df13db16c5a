#include "rigcal/report/console_summary.h"

#include <cmath>

#include "format_util.h"

namespace rigcal {

using internal::Format;
using internal::Num;

namespace {

// "           rejected 2 frame(s): f1: why; f2: why\n" (the first five), or "" for none.
std::string RejectedLine(const std::vector<std::string>& rejected) {
  if (rejected.empty()) return "";
  std::string out = Format("           rejected %zu frame(s):", rejected.size());
  for (size_t i = 0; i < rejected.size() && i < 5; ++i) {
    out += " " + rejected[i] + (i + 1 < rejected.size() ? ";" : "");
  }
  return out + (rejected.size() > 5 ? " ...\n" : "\n");
}

// `text` in red (bad) or yellow (weak) on a terminal.
std::string Paint(const std::string& text, bool color, bool bad) {
  if (!color) return text;
  return std::string(bad ? "\033[31m" : "\033[33m") + text + "\033[0m";
}

bool IsBad(ModelStatus s) {
  return s == ModelStatus::kInconsistent || s == ModelStatus::kUnobservable ||
         s == ModelStatus::kFailed;
}

std::string IntrinsicsColumn(const CameraReport& c) {
  if (c.intrinsics_given) return "given";
  return std::string("calibrated, ") + IntrinsicsStatusName(c.intrinsics.status);
}

// The rig of three or more cameras: camera positions, the graph's edges, the cycles.
std::string RigSection(const CalibrationReport& report, bool color) {
  const RigReport& rig = report.rig;
  auto name = [&](int i) { return report.cameras.at(i).name; };
  std::string out = "\nrig   (reference " + name(rig.reference_camera) + "; " + rig.method + ")\n";
  if (!rig.joint_summary.empty()) out += "  joint adjustment: " + rig.joint_summary + "\n";
  out += Format("  %-8s %28s %8s %8s %9s  %s\n", "camera", "position in ref [x y z] mm",
                "rot deg", "s_pos mm", "s_rot deg", "via");
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const RigCameraPose& c = rig.cameras[i];
    if (!c.connected) {
      out += Format("  %-8s ", name(i).c_str()) + Paint("not connected", color, true) + "\n";
      continue;
    }
    const internal::RigCameraFigures f = internal::FiguresOf(c);
    out += Format("  %-8s [%8.2f %8.2f %8.2f] %8.3f %8s %9s  %s\n", name(i).c_str(),
                  f.position_mm.x(), f.position_mm.y(), f.position_mm.z(),
                  RotationAngle(c.T_cam_ref) * internal::kRadToDeg,
                  Num(f.sigma_position_mm, "%.4f").c_str(), Num(f.sigma_rot_deg, "%.5f").c_str(),
                  c.via.c_str());
  }
  out += "  edges (recommended model, s_t mm; * spanning tree, + joins the parts):";
  for (const RigEdgeReport& e : rig.edges) {
    out += Format(" %s-%s ", name(e.camera_a).c_str(), name(e.camera_b).c_str()) +
           (e.model ? Format("%s %.3f%s%s", ExtrinsicModelName(*e.model), 1e3 * e.sigma_t_m, e.in_tree ? "*" : "",
                             e.attaches ? "+" : "")
                    : std::string("none")) +
           ";";
  }
  out += "\n";
  for (const RigCycleReport& c : rig.cycles) {
    std::string path;
    for (int k : c.cameras) path += name(k) + " -> ";
    path += name(c.cameras.front());
    const std::string verdict = c.flagged ? Paint("beyond 3 sigma: an edge is wrong", color, true)
                                          : std::string("within 3 sigma");
    out += Format("  cycle %s: %.4f deg, %.3f mm (sigma %.4f deg, %.3f mm), d2 %.1f / %.1f ",
                  path.c_str(), c.rotation_deg, 1e3 * c.translation_m, c.sigma_rotation_deg,
                  1e3 * c.sigma_translation_m, c.mahalanobis2, c.threshold) +
           verdict + "\n";
  }
  for (const std::string& n : rig.notes) out += "  note: " + n + "\n";
  return out;
}

}  // namespace

std::string ConsoleSummary(const CalibrationReport& report, bool color, bool include_warnings) {
  std::string out;
  out += "cameras\n";
  out += Format("  %-8s %-16s %9s %9s %9s %9s %8s %7s %s\n", "name", "model", "fx", "fy", "cx",
                "cy", "rms px", "frames", "intrinsics");
  for (const CameraReport& c : report.cameras) {
    const IntrinsicsStatus q = c.intrinsics.status;
    const bool bad = q == IntrinsicsStatus::kUnobservable || q == IntrinsicsStatus::kFailed;
    const bool flagged = bad || q == IntrinsicsStatus::kWeak;
    out += Format("  %-8s %-16s %9.3f %9.3f %9.3f %9.3f %8.3f %7d ", c.name.c_str(),
                  CameraModelName(c.camera.model_id).c_str(), c.camera.fx(), c.camera.fy(),
                  c.camera.cx(), c.camera.cy(), c.reprojection_rms_px, c.num_frames_used) +
           (flagged ? Paint(IntrinsicsColumn(c), color, bad) : IntrinsicsColumn(c)) + "\n";
    if (flagged) {
      for (const std::string& r : c.intrinsics.reasons) out += "           " + r + "\n";
      if (!c.intrinsics.advice.empty()) out += "           " + c.intrinsics.advice + "\n";
    }
    out += RejectedLine(c.rejected_frames);
    if (c.model_selection && c.model_selection->cross_validated) {
      out += "           model chosen by --models auto: " + c.model_selection->summary + "\n";
      out += Format("           %-17s %6s %10s %12s  %s\n", "candidate", "params", "train px",
                    "held-out px", "verdict");
      for (const ModelCandidateResult& m : c.model_selection->candidates) {
        out += Format("           %-17s %6d %10s %12s  %s\n", CameraModelName(m.model).c_str(),
                      m.num_params, m.rms_px >= 0 ? Format("%.4f", m.rms_px).c_str() : "-",
                      m.heldout_rms_px >= 0 ? Format("%.4f", m.heldout_rms_px).c_str() : "-",
                      m.verdict.c_str());
      }
    }
    if (c.odometry == "visual") {
      const VoTrackStats& t = c.vo.stats;
      out += Format("           visual odometry %s: %d/%d frames localised, %d keyframes, %d "
                    "points, features tracked median %.0f (min %d), reprojection RMS %.3f px\n",
                    c.vo.status.c_str(), t.frames_localised, t.frames_total, t.keyframes,
                    t.map_points, t.median_tracked_features, t.min_tracked_features,
                    t.reprojection_rms_px);
      if (c.vo.status != "ok") out += "           " + c.vo.message + "\n";
    }
  }
  for (const PairReport& p : report.pairs) {
    const std::string a = report.cameras.at(p.camera_a).name;
    const std::string b = report.cameras.at(p.camera_b).name;
    out += Format("\npair %s -> %s   (T_%s_%s: maps %s points into %s; mm, deg)\n", a.c_str(),
                  b.c_str(), b.c_str(), a.c_str(), a.c_str(), b.c_str());
    out += Format("  %-7s %-14s %26s %8s %8s %8s %17s %7s %5s\n", "model", "status",
                  "t [x y z] mm", "|t| mm", "rot deg", "s_rot", "s|t| est/Table I", "chi2/n",
                  "n");
    for (const ModelReport& m : p.models) {
      const internal::ModelFigures f = internal::FiguresOf(m);
      const char* eq = ExtrinsicModelEquation(m.model);
      std::string t = m.status == ModelStatus::kOk
                          ? Format("[%8.3f %8.3f %8.3f]", f.t_mm.x(), f.t_mm.y(), f.t_mm.z())
                          : std::string("-");
      const double s_rot = f.sigma_rot_deg.norm();
      const std::string status = Format("%-14s", ModelStatusName(m.status));
      out += Format("  %s %-6s", ExtrinsicModelName(m.model), eq) +
             (IsBad(m.status) ? Paint(status, color, true) : status) +
             Format(" %26s %8s %8s %8s %8s/%-8s %7s %5d\n", t.c_str(), Num(f.xi_mm).c_str(),
                    Num(f.angle_deg, "%.4f").c_str(), Num(s_rot, "%.4f").c_str(),
                    Num(f.sigma_xi_est_mm).c_str(), Num(f.sigma_xi_pred_mm).c_str(),
                    Num(f.chi2_per_dof, "%.2f").c_str(), m.num_measurements);
      if (m.status != ModelStatus::kOk && !m.reason.empty()) {
        out += "         " + m.reason + "\n";
      }
      for (size_t k = 1; k < m.diagnosis.size(); ++k) {
        out += "         cause " + std::to_string(k + 1) + ": " + m.diagnosis[k] + "\n";
      }
      out += RejectedLine(m.rejected_frames);
      if (std::isfinite(m.scale)) {
        out += Format("         visual odometry scale %.6f m per unit (sigma %.2g, %.3f%%)\n",
                      m.scale, m.sigma_scale, 100.0 * m.sigma_scale / m.scale);
      }
    }
    if (!p.board_copies.empty()) out += "  board copies " + p.board_copies + "\n";
    out += p.recommended ? Format("  recommended: Model %s. ", ExtrinsicModelName(*p.recommended))
                         : std::string("  no model can be recommended. ");
    out += p.recommendation + "\n";
    for (const std::string& n : p.notes) out += "  note: " + n + "\n";
  }
  if (report.cameras.size() >= 3) out += RigSection(report, color);
  const std::vector<std::string> refusals = report.Refusals();
  if (!refusals.empty()) {
    out += "\n" + Paint("no calibration written:", color, true) + "\n";
    for (const std::string& r : refusals) out += "  " + r + "\n";
  }
  if (include_warnings && !report.warnings.empty()) {
    out += "\nwarnings\n";
    for (const std::string& w : report.warnings) out += "  " + w + "\n";
  }
  return out;
}

}  // namespace rigcal
