// Model C (AX=XB) closed form after F. C. Park and B. J. Martin, "Robot sensor calibration:
// solving AX=XB on the Euclidean group", IEEE T-RA 10(5), 1994 (the paper's ref. [13]).
//
//   A = M_a'a, X = T_a_b, B = M_b'b:  A X = X B  (the paper's Eq. 6, 27, 28).
//     R_A R_X = R_X R_B  =>  alpha_i = R_X beta_i,  alpha = LogSO3(R_A), beta = LogSO3(R_B);
//     R_X = argmin_R sum_i |alpha_i - R beta_i|^2  (Park-Martin's (M^T M)^-1/2 M^T with
//     M = sum beta alpha^T, computed as an orthogonal Procrustes problem by SVD);
//     (R_A,i - I) t_X = R_X t_B,i - t_A,i  for all i, by linear least squares.
//   Near theta = pi the sign of Log's axis is ambiguous (alpha and -alpha both rotate by pi,
//   and noise picks either): each beta_i with theta > 2.5 rad takes the sign that agrees with a
//   sign-free first estimate from the Kronecker form (I3 (x) R_A - R_B^T (x) I3) vec(R_X) = 0
//   (Andreff et al. 2001). So rotations up to 180 degrees are handled, unlike OpenCV 4.6's
//   quaternion-based Tsai/Horaud/Daniilidis (opencv#24871).
//   Degenerate rotations (starting points for maximum likelihood, not estimates to report):
//   if no motion rotates by more than 0.01 rad, R_X = argmin sum |t_A - R t_B|^2 (exact then,
//   since (R_A - I) t_X = 0); if all rotate about one axis (sum alpha beta^T of rank < 2),
//   a small multiple of sum t_A t_B^T is added to fix R_X about that axis roughly.
#pragma once

#include <vector>

#include "rigcal/geometry/rigid3.h"

namespace rigcal {

// M_a[i] = M_a'a and M_b[i] = M_b'b of motion i. Writes one solution into *T_a_b (cleared
// first). Returns the number of solutions: 0 for empty or mismatched input or a non-finite
// result, else 1. Degenerate motions (no rotation, a single rotation axis) still yield a
// solution; the caller's observability test decides whether it means anything.
int SolveAxXbParkMartin(const std::vector<Rigid3>& M_a, const std::vector<Rigid3>& M_b,
                        std::vector<Rigid3>* T_a_b);

}  // namespace rigcal
