// Benchmark (not a test): rigcal's estimators against OpenCV 4.6 on the paper's Section V
// setup, over the theta sweep, same data for every method.
//
//   Model C: rigcal ML and Park-Martin closed form vs cv::calibrateHandEye's five methods.
//     OpenCV forms equations from ALL pairs of the absolute poses it is given, so it is fed a
//     "star": gripper2base_0 = I, gripper2base_k = M_a,k and target2cam_0 = I,
//     target2cam_k = M_b,k^-1, whose pairs (0, k) are exactly our motions (README, "rigcal simulate").
//     OpenCV 4.6's Tsai, Horaud and Daniilidis have a quaternion sign bug (opencv#24871,
//     fixed by PR #24897 after 4.6) and break down for large rotations.
//   Model B: rigcal ML and closed form vs cv::calibrateRobotWorldHandEye (Shah, Li), with
//     world2cam = P_v_b^-1, base2gripper = P_w_a^-1, so base2world = T_w_v^-1 and
//     gripper2cam = T_a_b^-1.
//   Model A: rigcal ML vs two pose-level baselines: the SE(3) mean (rigcal's closed form) and
//     the per-component median of the per-frame rvec/tvec, which is cv::stereoCalibrate's
//     initialisation (stereoCalibrate itself needs pixels; pixel-level BA is future work).
//
// Data: include/rigcal/simulation/paper_scenario.h (|t_a| = 10 m, |xi| = |eta| = 1 m, sigma_t = 0.01 m,
// sigma_theta = 0.001 rad per axis, left-perturbation noise, random rotation axes by default).
// Metrics per method and theta: RMSE of |xi| (paper's metric), RMSE of the rotation error
// angle and of the translation error vector of T_a_b, mean solve time per problem, and the
// number of failures (non-finite output or translation error > 0.5 m, kept in the RMSE).
//
// Usage: bench_estimators [--trials N] [--poses N] [--seed S] [--axes random|perpendicular]
//                         [--thetas 5,10,20,...] [--models ABC]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "rigcal/simulation/paper_scenario.h"
#include "rigcal/estimation/model_ax_b.h"
#include "rigcal/estimation/model_ax_xb.h"
#include "rigcal/estimation/model_ax_yb.h"
#include "rigcal/estimation/solvers/solve_ax_b.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/geometry/rotation.h"

namespace rigcal {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct Args {
  int trials = 100;
  int poses = 100;
  uint64_t seed = 2024;
  bool perpendicular = false;
  std::string models = "ABC";
  std::vector<double> thetas_deg = {5, 10, 20, 40, 60, 80, 100, 120, 140, 160, 180};
};

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "missing value for %s\n", k.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (k == "--trials")
      a.trials = std::atoi(next().c_str());
    else if (k == "--poses")
      a.poses = std::atoi(next().c_str());
    else if (k == "--seed")
      a.seed = std::strtoull(next().c_str(), nullptr, 10);
    else if (k == "--axes")
      a.perpendicular = next() == "perpendicular";
    else if (k == "--models")
      a.models = next();
    else if (k == "--thetas") {
      a.thetas_deg.clear();
      std::stringstream ss(next());
      std::string item;
      while (std::getline(ss, item, ',')) a.thetas_deg.push_back(std::atof(item.c_str()));
    } else {
      std::fprintf(stderr,
                   "usage: bench_estimators [--trials N] [--poses N] [--seed S] "
                   "[--axes random|perpendicular] [--thetas 5,10,...] [--models ABC]\n");
      std::exit(2);
    }
  }
  if (a.trials < 1 || a.poses < 3) {
    std::fprintf(stderr, "--trials must be >= 1 and --poses >= 3\n");
    std::exit(2);
  }
  return a;
}

// Accumulated errors of one method at one theta.
struct Stats {
  int n = 0, failures = 0;
  double sq_xi = 0.0, sq_rot = 0.0, sq_trans = 0.0, seconds = 0.0;
  void Add(const Rigid3& est, bool ok, const Rigid3& truth, double secs) {
    ++n;
    seconds += secs;
    const bool finite = ok && est.rotation.coeffs().allFinite() && est.translation.allFinite();
    if (!finite) {
      ++failures;
      sq_xi += 1.0;  // count a failure as a 1 m / 180 deg error
      sq_rot += M_PI * M_PI;
      sq_trans += 1.0;
      return;
    }
    const double dt = TranslationDistance(est, truth);
    if (dt > 0.5) ++failures;
    const double dxi = est.translation.norm() - truth.translation.norm();
    sq_xi += dxi * dxi;
    const double dr = RotationDistance(est, truth);
    sq_rot += dr * dr;
    sq_trans += dt * dt;
  }
  double RmseXi() const { return std::sqrt(sq_xi / n); }
  double RmseRot() const { return std::sqrt(sq_rot / n); }
  double RmseTrans() const { return std::sqrt(sq_trans / n); }
  double Ms() const { return 1e3 * seconds / n; }
};

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

cv::Mat CvR(const Rigid3& T) {
  cv::Mat m(3, 3, CV_64F);
  const Eigen::Matrix3d r = T.RotationMatrix();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.at<double>(i, j) = r(i, j);
  return m;
}
cv::Mat CvT(const Rigid3& T) {
  cv::Mat m(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) m.at<double>(i) = T.translation(i);
  return m;
}
bool FromCv(const cv::Mat& r, const cv::Mat& t, Rigid3* out) {
  if (r.empty() || t.empty()) return false;
  Eigen::Matrix3d rot;
  Eigen::Vector3d tr;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rot(i, j) = r.at<double>(i, j);
    tr(i) = t.at<double>(i);
  }
  if (!rot.allFinite() || !tr.allFinite()) return false;
  *out = Rigid3(ProjectToSO3(rot), tr);
  return true;
}

// Names and values of the columns of one model's table.
struct Table {
  std::string title;
  std::vector<std::string> methods;  // column order; methods[0] is rigcal ML
  std::map<double, std::map<std::string, Stats>> rows;
  std::map<double, double> sqrt_crb_xi;  // mean CRB of |xi|, sqrt
};

void Print(const Table& t, const char* peer_prefix) {
  const auto line = [&](const char* what, const std::function<double(const Stats&)>& f,
                        double scale, const char* unit) {
    std::printf("\n%s -- %s (%s); ratio = best %s peer / rigcal ML\n", t.title.c_str(), what, unit,
                peer_prefix);
    std::printf("%6s", "theta");
    if (!t.sqrt_crb_xi.empty() && std::string(what).find("|xi|") != std::string::npos) {
      std::printf(" %10s", "sqrtCRB");
    }
    for (const auto& m : t.methods) std::printf(" %11s", m.c_str());
    std::printf(" %8s %10s\n", "ratio", "best peer");
    for (const auto& [theta, stats] : t.rows) {
      std::printf("%6.0f", theta);
      if (!t.sqrt_crb_xi.empty() && std::string(what).find("|xi|") != std::string::npos) {
        std::printf(" %10.4f", scale * t.sqrt_crb_xi.at(theta));
      }
      double best = INFINITY;
      std::string best_name;
      for (const auto& m : t.methods) {
        const Stats& s = stats.at(m);
        const double v = f(s);
        if (s.failures > 0) {
          std::printf(" %8.4g(%d)", scale * v, s.failures);
        } else {
          std::printf(" %11.4f", scale * v);
        }
        if (m.rfind(peer_prefix, 0) == 0 && v < best) {
          best = v;
          best_name = m;
        }
      }
      std::printf(" %8.3f %10s\n", best / f(stats.at(t.methods[0])), best_name.c_str());
    }
  };
  line(
      "RMSE of |xi|", [](const Stats& s) { return s.RmseXi(); }, 1e3, "mm");
  line(
      "RMSE of rotation of T_ab", [](const Stats& s) { return s.RmseRot(); }, kRadToDeg, "deg");
  line(
      "RMSE of translation of T_ab", [](const Stats& s) { return s.RmseTrans(); }, 1e3, "mm");
  line(
      "solve time per problem", [](const Stats& s) { return s.Ms(); }, 1.0, "ms");
}

const std::vector<std::pair<std::string, cv::HandEyeCalibrationMethod>> kHandEye = {
    {"cv:Tsai", cv::CALIB_HAND_EYE_TSAI},
    {"cv:Park", cv::CALIB_HAND_EYE_PARK},
    {"cv:Horaud", cv::CALIB_HAND_EYE_HORAUD},
    {"cv:Andreff", cv::CALIB_HAND_EYE_ANDREFF},
    {"cv:Daniilid", cv::CALIB_HAND_EYE_DANIILIDIS}};

void RunModelC(const PaperScenario& setup, const PaperTruth& truth, Random& rng,
               std::map<std::string, Stats>* row, double* crb_xi) {
  const auto motions = MakeModelCMotions(truth, setup, &rng);
  auto t0 = Clock::now();
  const EstimationResult r = EstimateModelC(motions);
  const double secs = Since(t0);
  (*row)["rigcal ML"].Add(r.T_a_b, r.status == EstimationStatus::kOk, truth.T_a_b, secs);
  (*row)["rigcal PM"].Add(r.T_a_b_closed_form, r.status != EstimationStatus::kFailed, truth.T_a_b,
                          0.0);
  const double s = SigmaTranslationNorm(truth.T_a_b, CramerRaoBoundModelC(truth.T_a_b, motions));
  *crb_xi += s * s;
  // The star of absolute poses.
  std::vector<cv::Mat> rg{CvR(Rigid3())}, tg{CvT(Rigid3())}, rc{CvR(Rigid3())}, tc{CvT(Rigid3())};
  for (const auto& m : motions) {
    rg.push_back(CvR(m.a.pose));
    tg.push_back(CvT(m.a.pose));
    rc.push_back(CvR(m.b.pose.Inverse()));
    tc.push_back(CvT(m.b.pose.Inverse()));
  }
  for (const auto& [name, method] : kHandEye) {
    cv::Mat R, t;
    Rigid3 est;
    bool ok = true;
    t0 = Clock::now();
    try {
      cv::calibrateHandEye(rg, tg, rc, tc, R, t, method);
    } catch (const cv::Exception&) {
      ok = false;
    }
    const double cv_secs = Since(t0);
    ok = ok && FromCv(R, t, &est);
    (*row)[name].Add(est, ok, truth.T_a_b, cv_secs);
  }
}

void RunModelB(const PaperScenario& setup, const PaperTruth& truth, Random& rng,
               std::map<std::string, Stats>* row, double* crb_xi) {
  const auto pairs = MakeModelBPairs(truth, setup, &rng);
  auto t0 = Clock::now();
  const EstimationResult r = EstimateModelB(pairs);
  const double secs = Since(t0);
  (*row)["rigcal ML"].Add(r.T_a_b, r.status == EstimationStatus::kOk, truth.T_a_b, secs);
  (*row)["rigcal CF"].Add(r.T_a_b_closed_form, r.status != EstimationStatus::kFailed, truth.T_a_b,
                          0.0);
  const double s =
      SigmaTranslationNorm(truth.T_a_b, CramerRaoBoundModelB(truth.T_a_b, truth.T_w_v, pairs));
  *crb_xi += s * s;
  std::vector<cv::Mat> rw, tw, rb, tb;
  for (const auto& p : pairs) {
    const Rigid3 b_v = p.b.pose.Inverse(), a_w = p.a.pose.Inverse();
    rw.push_back(CvR(b_v));
    tw.push_back(CvT(b_v));
    rb.push_back(CvR(a_w));
    tb.push_back(CvT(a_w));
  }
  for (const auto& [name, method] :
       std::vector<std::pair<std::string, cv::RobotWorldHandEyeCalibrationMethod>>{
           {"cv:Shah", cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH},
           {"cv:Li", cv::CALIB_ROBOT_WORLD_HAND_EYE_LI}}) {
    cv::Mat r_bw, t_bw, r_gc, t_gc;
    Rigid3 b_a;
    bool ok = true;
    t0 = Clock::now();
    try {
      cv::calibrateRobotWorldHandEye(rw, tw, rb, tb, r_bw, t_bw, r_gc, t_gc, method);
    } catch (const cv::Exception&) {
      ok = false;
    }
    const double cv_secs = Since(t0);
    ok = ok && FromCv(r_gc, t_gc, &b_a);
    (*row)[name].Add(b_a.Inverse(), ok, truth.T_a_b, cv_secs);
  }
}

void RunModelA(const PaperScenario& setup, const PaperTruth& truth, Random& rng,
               std::map<std::string, Stats>* row, double* crb_xi) {
  const auto pairs = MakeModelAPairs(truth, setup, &rng);
  auto t0 = Clock::now();
  const EstimationResult r = EstimateModelA(pairs);
  const double secs = Since(t0);
  (*row)["rigcal ML"].Add(r.T_a_b, r.status == EstimationStatus::kOk, truth.T_a_b, secs);
  const double s = SigmaTranslationNorm(truth.T_a_b, CramerRaoBoundModelA(truth.T_a_b, pairs));
  *crb_xi += s * s;
  // SE(3) mean.
  std::vector<Rigid3> w_a, w_b, x;
  for (const auto& p : pairs) {
    w_a.push_back(p.a.pose);
    w_b.push_back(p.b.pose);
  }
  t0 = Clock::now();
  const bool ok = SolveAxB(w_a, w_b, &x) > 0;
  (*row)["b:SE3mean"].Add(ok ? x[0] : Rigid3(), ok, truth.T_a_b, Since(t0));
  // stereoCalibrate's initialisation: per-component median of the per-frame rvec and tvec.
  t0 = Clock::now();
  std::vector<double> comp[6];
  for (size_t i = 0; i < w_a.size(); ++i) {
    const Rigid3 xi = w_a[i].Inverse() * w_b[i];
    cv::Mat rvec;
    cv::Rodrigues(CvR(xi), rvec);
    for (int k = 0; k < 3; ++k) {
      comp[k].push_back(rvec.at<double>(k));
      comp[3 + k].push_back(xi.translation(k));
    }
  }
  double med[6];
  for (int k = 0; k < 6; ++k) {
    auto& c = comp[k];
    std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
    med[k] = c[c.size() / 2];
  }
  cv::Mat rvec = (cv::Mat_<double>(3, 1) << med[0], med[1], med[2]), rmat;
  cv::Rodrigues(rvec, rmat);
  Rigid3 median_est;
  const bool ok2 = FromCv(rmat, (cv::Mat_<double>(3, 1) << med[3], med[4], med[5]), &median_est);
  (*row)["b:cvMedian"].Add(median_est, ok2, truth.T_a_b, Since(t0));
}

}  // namespace
}  // namespace rigcal

int main(int argc, char** argv) {
  using namespace rigcal;
  const Args args = Parse(argc, argv);
  std::printf(
      "bench_estimators: %d trials x %d poses/motions per theta, seed %llu, %s "
      "rotation axes; OpenCV %s\n",
      args.trials, args.poses, static_cast<unsigned long long>(args.seed),
      args.perpendicular ? "perpendicular-to-xi" : "random", CV_VERSION);
  std::printf(
      "Setup: |t_a| = 10 m, |xi| = |eta| = 1 m, sigma_t = 0.01 m, sigma_theta = 0.001 "
      "rad per axis (paper Sec. V). Failures (non-finite or > 0.5 m off) in "
      "parentheses, counted in the RMSE.\n");
  Table ta{"Model A (AX=B)", {"rigcal ML", "b:SE3mean", "b:cvMedian"}, {}, {}};
  Table tb{"Model B (AX=YB)", {"rigcal ML", "rigcal CF", "cv:Shah", "cv:Li"}, {}, {}};
  Table tc{"Model C (AX=XB)", {"rigcal ML", "rigcal PM"}, {}, {}};
  for (const auto& m : kHandEye) tc.methods.push_back(m.first);
  const bool do_a = args.models.find('A') != std::string::npos;
  const bool do_b = args.models.find('B') != std::string::npos;
  const bool do_c = args.models.find('C') != std::string::npos;
  for (double theta_deg : args.thetas_deg) {
    PaperScenario setup;
    setup.theta = theta_deg / kRadToDeg;
    setup.count = args.poses;
    setup.axes = args.perpendicular ? RotationAxes::kPerpendicular : RotationAxes::kRandom;
    Random rng(args.seed + static_cast<uint64_t>(theta_deg * 1000));
    double crb_a = 0, crb_b = 0, crb_c = 0;
    for (int trial = 0; trial < args.trials; ++trial) {
      const auto truth = MakePaperTruth(setup, rng);
      if (do_a) RunModelA(setup, truth, rng, &ta.rows[theta_deg], &crb_a);
      if (do_b) RunModelB(setup, truth, rng, &tb.rows[theta_deg], &crb_b);
      if (do_c) RunModelC(setup, truth, rng, &tc.rows[theta_deg], &crb_c);
    }
    if (do_a) ta.sqrt_crb_xi[theta_deg] = std::sqrt(crb_a / args.trials);
    if (do_b) tb.sqrt_crb_xi[theta_deg] = std::sqrt(crb_b / args.trials);
    if (do_c) tc.sqrt_crb_xi[theta_deg] = std::sqrt(crb_c / args.trials);
    std::fprintf(stderr, "theta %.0f done\n", theta_deg);
  }
  if (do_c) Print(tc, "cv:");
  if (do_b) Print(tb, "cv:");
  if (do_a) Print(ta, "b:");
  return 0;
}
