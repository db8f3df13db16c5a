// The camera graph of a rig (private to the calibration module): which pairs are estimated,
// the spanning tree of the most informative edges, the joint pixel-level adjustment, the
// cameras attached through motions only, the cycle checks, and first-order propagation of
// independent error sources through compositions of transforms.
//
// Frames: T_a_b maps points of camera b into camera a; the rig's reference is camera 0;
// every covariance is over the left perturbation T = ExpSE3(delta) * T_hat (rigid3.h).
#pragma once

#include <map>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pair_models.h"
#include "rigcal/calibration/calibrate.h"
#include "rigcal/geometry/rigid3.h"
#include "rigcal/calibration/calibration_report.h"

namespace rigcal::internal {

// A transform whose error is a linear combination of independent error sources:
// delta = sum_s J[s] * e_s, with e_s ~ N(0, Cov_s) (first order).
struct SourcedTransform {
  Rigid3 T;
  std::map<int, Eigen::MatrixXd> J;  // source id -> 6 x dim(source)
};
// x * y and x^-1 with their error sources (delta_xy = delta_x + Ad(x) delta_y,
// delta_inv = -Ad(x^-1) delta_x).
SourcedTransform Compose(const SourcedTransform& x, const SourcedTransform& y);
SourcedTransform Inverse(const SourcedTransform& x);
// Cov(delta_x, delta_y) for sources with covariances `source_cov` (indexed by id).
Eigen::MatrixXd CrossCovariance(const SourcedTransform& x, const SourcedTransform& y,
                                const std::vector<Eigen::MatrixXd>& source_cov);

// Minimum spanning forest (Kruskal, ties broken by edge order) of `n` nodes over the edges
// with finite weight. Returns per edge whether it is in the forest.
std::vector<bool> SpanningForest(int n, const std::vector<std::pair<int, int>>& edges,
                                 const std::vector<double>& weights);
// The fundamental cycles of a forest: for each edge not in it (and with finite weight) whose
// ends the forest connects, the nodes c0 = edge.first, ..., c(k-1) = edge.second along the
// forest path; the cycle closes with the edge. `closing` gets the edge index of each.
std::vector<std::vector<int>> FundamentalCycles(int n, const std::vector<std::pair<int, int>>& edges,
                                                const std::vector<double>& weights,
                                                const std::vector<bool>& in_forest,
                                                std::vector<int>* closing);

// Frames in which each camera sees a board (usable pose), per pair frames both do, and frames
// in which both see the same board: (n x n) matrices, diagonal = the camera's own count.
// Cameras on visual odometry count as seeing no board.
void CountCovisibility(const std::vector<CameraState>& cameras, Eigen::MatrixXi* any_board,
                       Eigen::MatrixXi* common_board);

// The pairs (a < b) to estimate: every consecutive pair, and with three or more cameras every
// pair that sees a common board in at least 2 frames and is among the `max_partners` cameras
// either of its cameras shares the most such frames with (a rig of many cameras around one
// board would otherwise have N (N - 1) / 2 pairs); sorted.
std::vector<std::pair<int, int>> CandidatePairs(const Eigen::MatrixXi& common_board,
                                                int max_partners = 4);

// Fills report->rig from the cameras and the estimated pairs (report->pairs): for one
// camera the reference alone, for two the pair's recommendation, for three or more the
// graph, the joint adjustment and the cycles; the joint adjustment's refined intrinsics
// replace the cameras' (report->cameras) and are flagged in `intrinsics_adopted`.
// `any_board` and `common_board` are CountCovisibility's counts for `cameras`.
void BuildRig(const CalibrationInput& input, const CalibrateOptions& options,
              const std::vector<CameraState>& cameras, const std::vector<bool>& uses_vo,
              const Eigen::MatrixXi& any_board, const Eigen::MatrixXi& common_board,
              CalibrationReport* report, std::vector<bool>* intrinsics_adopted);

}  // namespace rigcal::internal
