#include "bundle_adjustment.h"

#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <ceres/ceres.h>

#include "point_reprojection_error.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/geometry/se3_manifold.h"
#include "rigcal/util/error.h"

namespace rigcal::vo {
namespace {

ceres::CostFunction* MakeCost(const Camera& camera, const Eigen::Vector2d& pixel) {
  return VisitCameraModel(camera.model_id, [&](auto model) -> ceres::CostFunction* {
    using Model = decltype(model);
    return PointReprojectionError<Model>::Create(camera.params.data(), pixel);
  });
}

// IRLS weight rho'(|r|^2) of the Huber loss with threshold `huber`.
double HuberWeight(double residual_norm, double huber) {
  return residual_norm <= huber ? 1.0 : huber / residual_norm;
}

// Jacobian of the centre c of Exp(delta) T_world_cam with respect to delta:
// c' = ExpSO3(omega) c + v to first order, so dc = [-hat(c)  I] delta.
Eigen::Matrix<double, 3, 6> CentreJacobian(const Eigen::Vector3d& centre) {
  Eigen::Matrix<double, 3, 6> j;
  j << -Hat(centre), Eigen::Matrix3d::Identity();
  return j;
}

// Inverse of a symmetric positive semi-definite 3x3 matrix, by eigenvalues,
// with directions below 1e-12 of the largest eigenvalue left out (a point
// without depth information still constrains the poses' rotation).
Eigen::Matrix3d PseudoInverse3(const Eigen::Matrix3d& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(m);
  const Eigen::Vector3d values = eigen.eigenvalues();
  const double largest = values.maxCoeff();
  Eigen::Vector3d inverse = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (values[i] > 1e-12 * largest) inverse[i] = 1.0 / values[i];
  }
  return eigen.eigenvectors() * inverse.asDiagonal() * eigen.eigenvectors().transpose();
}

// Levenberg-Marquardt on one thread (deterministic): dense QR for a pose
// alone, Schur elimination of the points otherwise (sparse for many poses).
ceres::Solver::Options SolverOptions(bool fix_points, int variable_poses, int iterations) {
  ceres::Solver::Options options;
  options.max_num_iterations = iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  if (fix_points) {
    options.linear_solver_type = ceres::DENSE_QR;
  } else if (variable_poses > 40 &&
             ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    options.linear_solver_type = ceres::SPARSE_SCHUR;
  } else {
    options.linear_solver_type = ceres::DENSE_SCHUR;
  }
  return options;
}

}  // namespace

double ReprojectionError(const Camera& camera, const Frame& frame, const Track& track,
                         const Observation& observation) {
  Eigen::Vector2d projected;
  if (!camera.Project(frame.cam_from_world * track.point_in_world, &projected)) {
    return std::numeric_limits<double>::infinity();
  }
  return (projected - observation.pixel).norm();
}

AdjustmentSummary BundleAdjust(const Camera& camera, const std::vector<int>& variable_frames,
                               const std::vector<int>& fixed_frames,
                               const std::vector<int>& tracks, bool fix_points,
                               const AdjustmentOptions& options, Map* map) {
  const int frame_count = static_cast<int>(map->frames.size());
  std::vector<char> role(frame_count, 0);  // 1 variable, 2 fixed
  for (int f : variable_frames) role[f] = 1;
  for (int f : fixed_frames) {
    if (role[f] == 0) role[f] = 2;
  }
  std::vector<std::array<double, 7>> poses(frame_count);
  for (int f = 0; f < frame_count; ++f) {
    if (role[f] != 0) {
      RIGCAL_CHECK(map->frames[f].localised) << "frame " << f << " is not localised";
      poses[f] = PackRigid3(map->frames[f].cam_from_world);
    }
  }

  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  Se3LeftManifold manifold;
  ceres::HuberLoss loss(options.huber_px);
  std::vector<char> pose_added(frame_count, 0);
  AdjustmentSummary summary;
  for (int id : tracks) {
    Track& track = map->tracks[id];
    if (!track.HasGoodPoint()) continue;
    for (const Observation& observation : track.observations) {
      if (observation.outlier || role[observation.frame] == 0) continue;
      // Ceres cannot start from a point behind a camera (the functor fails there).
      if (!((map->frames[observation.frame].cam_from_world * track.point_in_world).z() > 0.0)) {
        continue;
      }
      double* pose = poses[observation.frame].data();
      problem.AddResidualBlock(MakeCost(camera, observation.pixel), &loss, pose,
                               track.point_in_world.data());
      if (!pose_added[observation.frame]) {
        pose_added[observation.frame] = 1;
        problem.SetManifold(pose, &manifold);
        if (role[observation.frame] == 2) problem.SetParameterBlockConstant(pose);
      }
      ++summary.residuals;
    }
    if (fix_points && problem.HasParameterBlock(track.point_in_world.data())) {
      problem.SetParameterBlockConstant(track.point_in_world.data());
    }
  }
  if (summary.residuals == 0) return summary;

  int variable_poses = 0;
  for (int f = 0; f < frame_count; ++f) variable_poses += pose_added[f] && role[f] == 1;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(SolverOptions(fix_points, variable_poses, options.max_iterations), &problem,
               &ceres_summary);
  summary.usable = ceres_summary.IsSolutionUsable();
  summary.initial_rms_px = std::sqrt(2.0 * ceres_summary.initial_cost / summary.residuals);
  summary.final_rms_px = std::sqrt(2.0 * ceres_summary.final_cost / summary.residuals);
  if (summary.usable) {
    for (int f = 0; f < frame_count; ++f) {
      if (pose_added[f] && role[f] == 1) {
        map->frames[f].cam_from_world = UnpackRigid3(poses[f].data());
      }
    }
  }
  return summary;
}

AdjustmentSummary RefinePose(const Camera& camera, int frame, const AdjustmentOptions& options,
                             Map* map) {
  return BundleAdjust(camera, {frame}, {}, map->frames[frame].tracks, /*fix_points=*/true, options,
                      map);
}

namespace {

// Sums over the tracks of the Gauss-Newton information with each point
// eliminated (Schur complement) and of the clustered "meat" u_t u_t^T, over
// the left perturbations of T_world_cam of `frames` (6L x 6L).
struct Information {
  Eigen::MatrixXd info;
  Eigen::MatrixXd meat;
  double weighted_squares = 0.0;
  double squares = 0.0;
  int observations = 0;
  int points = 0;
  // Per block l (frames[l]): sum of squared residuals and observations.
  std::vector<double> frame_squares;
  std::vector<int> frame_observations;
};

Information AccumulateInformation(const Camera& camera, const Map& map,
                                  const std::vector<int>& frames, double huber_px) {
  const int count = static_cast<int>(frames.size());
  std::vector<int> block(map.frames.size(), -1);
  for (int l = 0; l < count; ++l) block[frames[l]] = l;
  // T_world_cam = T_cam_world^-1 => delta_cw = -Ad(T_cam_world) delta_wc: the
  // Jacobians are taken in delta_cw and carried to delta_wc per block.
  std::vector<Matrix6d> to_cw(count);
  for (int l = 0; l < count; ++l) to_cw[l] = -Adjoint(map.frames[frames[l]].cam_from_world);
  Information sum;
  sum.info = Eigen::MatrixXd::Zero(6 * count, 6 * count);
  sum.meat = Eigen::MatrixXd::Zero(6 * count, 6 * count);
  sum.frame_squares.assign(count, 0.0);
  sum.frame_observations.assign(count, 0);
  std::vector<int> seen;
  std::vector<Eigen::Matrix<double, 6, 3>> cross;
  std::vector<Vector6d> gradient;
  for (const Track& track : map.tracks) {
    if (!track.HasGoodPoint()) continue;
    seen.clear();
    for (const Observation& o : track.observations) {
      if (!o.outlier && block[o.frame] >= 0) seen.push_back(o.frame);
    }
    if (seen.size() < 2) continue;
    cross.assign(seen.size(), Eigen::Matrix<double, 6, 3>::Zero());
    gradient.assign(seen.size(), Vector6d::Zero());
    Eigen::Matrix3d point_info = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < seen.size(); ++i) {
      const Frame& frame = map.frames[seen[i]];
      const Eigen::Vector3d point_in_cam = frame.cam_from_world * track.point_in_world;
      Eigen::Vector2d projected;
      Eigen::Matrix<double, 2, 3> d_pixel;
      if (!camera.Project(point_in_cam, &projected, &d_pixel)) continue;
      const Eigen::Vector2d residual = projected - track.Find(seen[i])->pixel;
      const double w = HuberWeight(residual.norm(), huber_px);
      Eigen::Matrix<double, 3, 6> d_point_d_pose;
      d_point_d_pose << -Hat(point_in_cam), Eigen::Matrix3d::Identity();
      const int l = block[seen[i]];
      const Eigen::Matrix<double, 2, 6> j_pose = d_pixel * d_point_d_pose * to_cw[l];
      const Eigen::Matrix<double, 2, 3> j_point = d_pixel * frame.cam_from_world.RotationMatrix();
      sum.info.block<6, 6>(6 * l, 6 * l) += w * j_pose.transpose() * j_pose;
      cross[i] = w * j_pose.transpose() * j_point;
      gradient[i] = w * j_pose.transpose() * residual;
      point_info += w * j_point.transpose() * j_point;
      sum.weighted_squares += w * residual.squaredNorm();
      sum.squares += residual.squaredNorm();
      ++sum.observations;
      sum.frame_squares[l] += residual.squaredNorm();
      ++sum.frame_observations[l];
    }
    ++sum.points;
    const Eigen::Matrix3d point_cov = PseudoInverse3(point_info);
    for (size_t i = 0; i < seen.size(); ++i) {
      const Eigen::Matrix<double, 6, 3> left = cross[i] * point_cov;
      for (size_t j = 0; j < seen.size(); ++j) {
        const int li = block[seen[i]], lj = block[seen[j]];
        sum.info.block<6, 6>(6 * li, 6 * lj) -= left * cross[j].transpose();
        sum.meat.block<6, 6>(6 * li, 6 * lj) += gradient[i] * gradient[j].transpose();
      }
    }
  }
  return sum;
}

// The gauge-constrained inverse C0 of the information `info` (6L x 6L):
// block `origin` removed (fixed pose), bordered with the constraint
// g^T delta_scale = 0 on block `scale`. Returns C0 over the kept indices
// `*keep` (6 (L - 1) of them, into 0..6L-1).
Eigen::MatrixXd GaugeInverse(const Eigen::MatrixXd& info, int origin, int scale,
                             const Eigen::Matrix<double, 1, 6>& g, std::vector<int>* keep) {
  const int count = static_cast<int>(info.rows() / 6);
  keep->clear();
  for (int l = 0; l < count; ++l) {
    for (int k = 0; l != origin && k < 6; ++k) keep->push_back(6 * l + k);
  }
  const int reduced = static_cast<int>(keep->size());
  Eigen::MatrixXd bordered = Eigen::MatrixXd::Zero(reduced + 1, reduced + 1);
  for (int a = 0; a < reduced; ++a) {
    for (int b = 0; b < reduced; ++b) bordered(a, b) = info((*keep)[a], (*keep)[b]);
  }
  const int scale_index = scale < origin ? 6 * scale : 6 * (scale - 1);
  // Scale the constraint row like the information, for the conditioning of the LU.
  const double row_scale = std::sqrt(std::max(bordered.diagonal().maxCoeff(), 1e-300));
  bordered.block<1, 6>(reduced, scale_index) = row_scale * g;
  bordered.block<6, 1>(scale_index, reduced) = row_scale * g.transpose();
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(reduced + 1, reduced);
  rhs.topRows(reduced).setIdentity();
  const Eigen::MatrixXd c0 = bordered.partialPivLu().solve(rhs).topRows(reduced);
  return 0.5 * (c0 + c0.transpose());
}

}  // namespace

PoseCovariance ComputePoseCovariance(const Camera& camera, const Map& map,
                                     const std::vector<int>& frames, int origin, int scale,
                                     double huber_px, double fixed_sigma_px) {
  const int count = static_cast<int>(frames.size());
  RIGCAL_CHECK(origin >= 0 && origin < count && scale >= 0 && scale < count && origin != scale);
  const Information sum = AccumulateInformation(camera, map, frames, huber_px);
  RIGCAL_CHECK_GT(sum.observations, 0);
  const Eigen::Vector3d c_origin = CameraCentre(map.frames[frames[origin]]);
  const Eigen::Vector3d c_scale = CameraCentre(map.frames[frames[scale]]);
  const double baseline = (c_scale - c_origin).norm();
  RIGCAL_CHECK_GT(baseline, 0.0);
  const Eigen::Vector3d u = (c_scale - c_origin) / baseline;
  std::vector<int> keep;
  const Eigen::MatrixXd c0 =
      GaugeInverse(sum.info, origin, scale, u.transpose() * CentreJacobian(c_scale), &keep);
  const int reduced = static_cast<int>(keep.size());
  Eigen::MatrixXd meat(reduced, reduced);
  for (int a = 0; a < reduced; ++a) {
    for (int b = 0; b < reduced; ++b) meat(a, b) = sum.meat(keep[a], keep[b]);
  }

  PoseCovariance result;
  result.observations = sum.observations;
  result.points = sum.points;
  const int dof = 2 * sum.observations - (6 * count + 3 * sum.points - 7);
  result.rms_px = std::sqrt(sum.squares / sum.observations);
  result.frame_rms_px.assign(count, -1.0);
  for (int l = 0; l < count; ++l) {
    if (sum.frame_observations[l] > 0) {
      result.frame_rms_px[l] = std::sqrt(sum.frame_squares[l] / sum.frame_observations[l]);
    }
  }
  result.sigma_px =
      fixed_sigma_px > 0.0 ? fixed_sigma_px : std::sqrt(sum.weighted_squares / std::max(dof, 1));
  // Only the pose parameters attenuate the tracks' gradient contributions (the
  // points' projection is part of the meat itself), so the small-sample
  // factor counts the 6 L - 7 pose parameters.
  const double small_sample =
      2.0 * sum.observations / std::max(2 * sum.observations - (6 * count - 7), 1);
  const Eigen::MatrixXd sandwich = small_sample * c0 * meat * c0;
  result.independent = Eigen::MatrixXd::Zero(6 * count, 6 * count);
  result.clustered = Eigen::MatrixXd::Zero(6 * count, 6 * count);
  for (int a = 0; a < reduced; ++a) {
    for (int b = 0; b < reduced; ++b) {
      result.independent(keep[a], keep[b]) = result.sigma_px * result.sigma_px * c0(a, b);
      result.clustered(keep[a], keep[b]) = 0.5 * (sandwich(a, b) + sandwich(b, a));
    }
  }
  return result;
}

double DistanceVariance(const Eigen::MatrixXd& cov, int a, int b, const Eigen::Vector3d& c_a,
                        const Eigen::Vector3d& c_b) {
  const double distance = (c_b - c_a).norm();
  if (!(distance > 0.0)) return 0.0;
  const Eigen::Vector3d u = (c_b - c_a) / distance;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(cov.rows());
  g.segment<6>(6 * b) += (u.transpose() * CentreJacobian(c_b)).transpose();
  g.segment<6>(6 * a) -= (u.transpose() * CentreJacobian(c_a)).transpose();
  return g.dot(cov * g);
}

}  // namespace rigcal::vo
