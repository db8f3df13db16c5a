#include <cmath>
#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/report/console_summary.h"
#include "rigcal/report/html_report.h"
#include "rigcal/report/results_writer.h"

namespace rigcal {
namespace {

Camera EurocLikeCamera() {
  Camera c;
  c.model_id = CameraModelId::kPinholeRadtan;
  c.width = 752;
  c.height = 480;
  c.params = {458.654, 457.296, 367.215, 248.375, -0.2834, 0.0739, 0.00019, 1.76e-05};
  return c;
}

// A two-camera report: Model A ok (T_a_b known), B not applicable, C unobservable.
CalibrationReport MakeReport() {
  CalibrationReport r;
  r.dataset = "test_images/stereo_aprilgrid";
  r.target_file = "target.yaml";
  for (const char* name : {"cam0", "cam1"}) {
    CameraReport c;
    c.name = name;
    c.camera = EurocLikeCamera();
    c.reprojection_rms_px = 0.071;
    c.num_frames_used = 12;
    c.num_corners = 1500;
    for (int i = 0; i < 200; ++i) {
      c.residuals.emplace_back(0.05 * std::sin(i), 0.05 * std::cos(1.7 * i));
      c.corner_pixels.emplace_back(3.7 * i, 2.3 * i);
    }
    r.cameras.push_back(c);
  }
  PairReport p;
  ModelReport a;
  a.model = ExtrinsicModel::kA;
  a.status = ModelStatus::kOk;
  a.num_measurements = 12;
  a.estimate.status = EstimationStatus::kOk;
  a.estimate.T_a_b = Rigid3(ExpSO3(Eigen::Vector3d(0.01, -0.002, 0.003)),
                            Eigen::Vector3d(0.110074, -0.000157, 0.000889));
  a.estimate.cov = Matrix6d::Identity() * 1e-8;
  a.estimate.cov(5, 5) = 4e-8;
  a.estimate.xi_norm = a.estimate.T_a_b.translation.norm();
  a.estimate.sigma_xi_norm = 1e-4;
  a.estimate.chi2_per_dof = 1.02;
  a.prediction.sigma_xi_norm = 0.6e-4;
  a.prediction.equation = "Eq. 21";
  ModelReport b;
  b.model = ExtrinsicModel::kB;
  b.status = ModelStatus::kNotApplicable;
  b.reason = "the cameras see the same board";
  ModelReport c;
  c.model = ExtrinsicModel::kC;
  c.status = ModelStatus::kUnobservable;
  c.num_measurements = 11;
  c.estimate.status = EstimationStatus::kUnobservable;
  c.estimate.observability.directions = {"unobservable: all of xi: the motions contain no rotation"};
  c.estimate.observability.advice = "rotate the rig about two different axes";
  c.prediction.sigma_xi_norm = std::numeric_limits<double>::infinity();
  c.theta = {0.1, 0.5, 1.0};
  p.models = {a, b, c};
  p.recommended = ExtrinsicModel::kA;
  p.recommendation = "Model A has the lowest trustworthy sigma.";
  r.pairs.push_back(p);
  r.warnings.push_back("frame 17 only in cam0");
  return r;
}

TEST(ResultsJson, ContractFieldsAndKalibrDirection) {
  const CalibrationReport r = MakeReport();
  const auto j = nlohmann::json::parse(ResultsJsonString(r));
  ASSERT_EQ(j["pairs"].size(), 1u);
  const auto& A = j["pairs"][0]["models"]["A"];
  EXPECT_EQ(A["status"], "ok");
  EXPECT_EQ(j["pairs"][0]["recommended"], "A");
  EXPECT_EQ(j["pairs"][0]["models"]["B"]["status"], "not_applicable");
  EXPECT_EQ(j["pairs"][0]["models"]["C"]["status"], "unobservable");
  // T is T_cn_cnm1 = T_a_b^-1.
  const Eigen::Matrix4d expected = r.pairs[0].models[0].estimate.T_a_b.Inverse().ToMatrix();
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(A["T"][i][k].get<double>(), expected(i, k));
  }
  // cov transported with the inverse's Jacobian.
  const Matrix6d cov = InverseCovariance(r.pairs[0].models[0].estimate.T_a_b,
                                         r.pairs[0].models[0].estimate.cov);
  EXPECT_NEAR(A["cov"][5][5].get<double>(), cov(5, 5), 1e-20);
  EXPECT_NEAR(A["sigma_rot_deg"][0].get<double>(), std::sqrt(cov(0, 0)) * 180 / M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(A["sigma_xi_norm_m"]["estimator"].get<double>(), 1e-4);
  EXPECT_DOUBLE_EQ(A["sigma_xi_norm_m"]["predicted"].get<double>(), 0.6e-4);
  // Infinite prediction is null, not an invalid token.
  EXPECT_TRUE(j["pairs"][0]["models"]["C"]["sigma_xi_norm_m"]["predicted"].is_null());
  EXPECT_EQ(j["cameras"][1]["name"], "cam1");
  EXPECT_DOUBLE_EQ(j["cameras"][0]["intrinsics"][0].get<double>(), 458.654);
  // Deterministic.
  EXPECT_EQ(ResultsJsonString(r), ResultsJsonString(MakeReport()));
}

TEST(StereoFile, ReadableByOpenCvFileStorage) {
  const CalibrationReport r = MakeReport();
  cv::FileStorage fs(StereoFileString(r, 0), cv::FileStorage::READ | cv::FileStorage::MEMORY);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat R, T, K1, D2;
  fs["R"] >> R;
  fs["T"] >> T;
  fs["K1"] >> K1;
  fs["D2"] >> D2;
  const Rigid3 expected = r.pairs[0].models[0].estimate.T_a_b.Inverse();
  EXPECT_NEAR(T.at<double>(0), expected.translation.x(), 1e-15);
  EXPECT_NEAR(R.at<double>(1, 2), expected.RotationMatrix()(1, 2), 1e-15);
  EXPECT_DOUBLE_EQ(K1.at<double>(0, 2), 367.215);
  EXPECT_EQ(D2.total(), 4u);
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 752);
}

TEST(Camchain, RecommendedExtrinsicsAsTcnCnm1) {
  const Camchain chain = CamchainFromReport(MakeReport());
  ASSERT_EQ(chain.cameras.size(), 2u);
  ASSERT_TRUE(chain.cameras[1].T_cn_cnm1.has_value());
  EXPECT_NEAR(chain.cameras[1].T_cn_cnm1->Inverse().translation.x(), 0.110074, 1e-15);
}

int CountPlots(const std::string& html) {
  const std::regex img("<img alt=\"[^\"]*\" src=\"data:image/png;base64,iVBORw0KGgo");
  return static_cast<int>(std::distance(std::sregex_iterator(html.begin(), html.end(), img),
                                        std::sregex_iterator()));
}

TEST(Html, SelfContainedWithEveryPlot) {
  CalibrationReport report = MakeReport();
  const std::string html = HtmlReportString(report);
  // 2 cameras x (scatter + heat map) + sigma bars + theta histogram.
  EXPECT_EQ(CountPlots(html), 6);
  // The per-frame RMS plot of a camera with board poses.
  report.cameras[0].frame_ids = {"0", "1", "2"};
  report.cameras[0].frame_rms_px = {0.07, 0.9, 0.08};
  report.cameras[0].frame_usable = {true, false, true};
  const std::string with_frames = HtmlReportString(report);
  EXPECT_EQ(CountPlots(with_frames), 7);
  EXPECT_NE(with_frames.find("alt=\"Reprojection RMS per frame cam0\""), std::string::npos);
  // A visual-odometry camera: features per frame and the trajectory instead of corner plots.
  report.cameras[1].odometry = "visual";
  report.cameras[1].vo.status = "ok";
  report.cameras[1].vo.tracked_features = {0, 310, 295, 280};
  report.cameras[1].vo.localised = {true, true, true, false};
  report.cameras[1].vo.keyframe = {true, false, true, false};
  report.cameras[1].vo.centres = {{0, 0, 0}, {0.1, 0, 0.02}, {0.2, 0.01, 0.05}};
  const std::string with_vo = HtmlReportString(report);
  EXPECT_EQ(CountPlots(with_vo), 7 - 2 + 2);
  EXPECT_EQ(with_vo.find("Visual-odometry reprojection residuals"), std::string::npos);
  // With the final adjustment's per-frame RMS: a third plot.
  report.cameras[1].vo.reprojection_rms_px = {0.21, 0.25, 0.9, -1.0};
  const std::string with_residuals = HtmlReportString(report);
  EXPECT_EQ(CountPlots(with_residuals), 7 - 2 + 3);
  EXPECT_NE(with_residuals.find("alt=\"Visual-odometry reprojection residuals cam1\""),
            std::string::npos);
  EXPECT_NE(with_vo.find("alt=\"Features tracked per frame cam1\""), std::string::npos);
  EXPECT_NE(with_vo.find("alt=\"Visual-odometry trajectory cam1 (from above)\""),
            std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_NE(html.find("rotate the rig about two different axes"), std::string::npos);
}

TEST(Base64, Rfc4648Vectors) {
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("foo"), "Zm9v");
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
}

TEST(Console, TableRowsAndRecommendation) {
  const std::string s = ConsoleSummary(MakeReport());
  EXPECT_NE(s.find("pair cam0 -> cam1"), std::string::npos) << s;
  // |t| = 110.078 mm on the A row.
  EXPECT_NE(s.find("A AX=B  ok"), std::string::npos) << s;
  EXPECT_NE(s.find("110.0"), std::string::npos) << s;
  EXPECT_NE(s.find("C AX=XB unobservable"), std::string::npos) << s;
  EXPECT_NE(s.find("recommended: Model A"), std::string::npos) << s;
}

}  // namespace
}  // namespace rigcal
