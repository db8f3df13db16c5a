// OpenCV's hand-eye solvers as Monte Carlo peers (PeerSolver), for `rigcal simulate --opencv`
// and tools/bench/bench_simulate. The header holds no OpenCV type; link
// rigcal_simulation_opencv.
//
//  Model C, cv::calibrateHandEye (Tsai, Park, Horaud, Andreff, Daniilidis): OpenCV forms its
//    equations from ALL pairs of the absolute poses it is given, so it gets a "star" whose pairs
//    (0, k) are exactly the trial's motions: gripper2base_0 = I, gripper2base_k = M_a'a,k;
//    target2cam_0 = I, target2cam_k = M_b'b,k^-1 (README, "rigcal simulate"; fed an integrated trajectory its
//    error grows 16-33x). Its gripper2cam output is T_a_b.
//    OpenCV 4.6 (Debian 12) has a quaternion sign bug in Tsai, Horaud and Daniilidis
//    (opencv/opencv#24871, fixed by PR #24897 after 4.6): they break down once rotations exceed
//    about 60-90 degrees, even without noise. Park and Andreff are unaffected.
//  Model B, cv::calibrateRobotWorldHandEye (Shah, Li): world2cam = P_v_b^-1,
//    base2gripper = P_w_a^-1; its gripper2cam output is T_a_b^-1.
//  Model A: OpenCV has no pose-level AX=B solver (stereoCalibrate needs pixels): no peer.
#pragma once

#include <string>
#include <vector>

#include "rigcal/simulation/monte_carlo.h"

namespace rigcal {

// The seven peers: opencv_tsai, opencv_park, opencv_horaud, opencv_andreff, opencv_daniilidis
// (Model C) and opencv_shah, opencv_li (Model B).
std::vector<PeerSolver> OpenCvHandEyePeers();

// "4.6.0" (CV_VERSION).
std::string OpenCvVersion();

}  // namespace rigcal
