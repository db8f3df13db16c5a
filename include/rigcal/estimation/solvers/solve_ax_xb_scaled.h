// Model C (AX=XB) closed form when camera b's translations are known only up to a scale s
// (monocular visual odometry): Park-Martin rotation, then linear least squares in [t_X; s].
//
//   A = M_a'a (metric), X = T_a_b (metric), B = M_b'b (translation in VO units),
//   A X = X S(B), S(R, t) = (R, s t):
//     R_A R_X = R_X R_B  =>  R_X from SolveAxXbParkMartin (its rotation does not depend on
//                            the translations' scale: rotation vectors, and in its degenerate
//                            branches sum t_A t_B^T, which a positive s only rescales);
//     (R_A,i - I) t_X - s R_X t_B,i = -t_A,i  for all i, by least squares over [t_X; s]
//     (column-pivoted QR; unweighted, metres).
#pragma once

#include <vector>

#include "rigcal/geometry/rigid3.h"

namespace rigcal {

// M_a[i] = M_a'a and M_b[i] = M_b'b (VO units) of motion i. Writes one solution into *T_a_b
// and *scale (both cleared first). Returns the number of solutions: 0 for empty or mismatched
// input or a non-finite result, else 1. The least-squares s is written whatever its sign:
// s <= 0 means camera b's translations do not determine the scale (they are zero or noise:
// the s column vanishes and the pivoted QR returns s = 0) or contradict camera a's motions;
// the caller diagnoses which. Degenerate rotations as in SolveAxXbParkMartin.
int SolveAxXbScaled(const std::vector<Rigid3>& M_a, const std::vector<Rigid3>& M_b,
                    std::vector<Rigid3>* T_a_b, std::vector<double>* scale);

}  // namespace rigcal
