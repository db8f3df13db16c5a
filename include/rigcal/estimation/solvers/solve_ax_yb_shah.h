// Model B (AX=YB) closed form after M. Shah, "Solving the robot-world/hand-eye calibration
// problem using the Kronecker product", ASME J. Mechanisms and Robotics 5(3), 2013.
//
//   A = P_w_a, X = T_a_b, Y = T_w_v, B = P_v_b:  A X = Y B  (the paper's Eq. 5). With
//   column-major vec and vec(M N K) = (K^T (x) M) vec(N):
//     R_A R_X = R_Y R_B     <=>  [ I3 (x) R_A ,  -(R_B^T (x) I3) ] [vec R_X; vec R_Y] = 0,
//     R_A t_X + t_A = R_Y t_B + t_Y  <=>  [ R_A , -I3 ] [t_X; t_Y] = R_Y t_B - t_A.
//   The rotations come from the null vector of the stacked 9N x 18 system (scaled so that
//   det R_X = 1, then projected onto SO(3)), the translations from linear least squares.
#pragma once

#include <vector>

#include "rigcal/geometry/rigid3.h"

namespace rigcal {

// T_w_a[i]: camera a's pose in board frame w; T_v_b[i]: camera b's pose in board frame v, at
// the same instant i. Writes one solution into *T_a_b and *T_w_v (cleared first). Returns the
// number of solutions: 0 for fewer than 2 or mismatched poses or a non-finite result, else 1.
// Degenerate data (e.g. no rotation) still yields a solution; the caller's observability test
// decides whether it means anything.
int SolveAxYbShah(const std::vector<Rigid3>& T_w_a, const std::vector<Rigid3>& T_v_b,
                  std::vector<Rigid3>* T_a_b, std::vector<Rigid3>* T_w_v);

}  // namespace rigcal
