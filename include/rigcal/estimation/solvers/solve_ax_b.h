// Model A (AX=B) closed form.
//
//   A = P_w_a, X = T_a_b, B = P_w_b:  P_w_a X = P_w_b  (the paper's Eq. 4), so each frame gives
//   X_i = P_w_a,i^-1 P_w_b,i, and the estimate is their SE(3) mean (MeanSE3: chordal L2 mean of
//   the rotations, arithmetic mean of the translations).
#pragma once

#include <vector>

#include "rigcal/geometry/rigid3.h"

namespace rigcal {

// T_w_a[i], T_w_b[i]: the two cameras' poses in the common frame w at frame i.
// Writes the solution into *T_a_b (cleared first). Returns the number of solutions: 0 for
// empty or mismatched input or when the rotation mean is not unique, else 1.
int SolveAxB(const std::vector<Rigid3>& T_w_a, const std::vector<Rigid3>& T_w_b,
             std::vector<Rigid3>* T_a_b);

}  // namespace rigcal
