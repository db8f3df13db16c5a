#include "rigcal/estimation/solvers/solve_ax_b.h"

#include "rigcal/util/error.h"

namespace rigcal {

int SolveAxB(const std::vector<Rigid3>& T_w_a, const std::vector<Rigid3>& T_w_b,
             std::vector<Rigid3>* T_a_b) {
  RIGCAL_CHECK(T_a_b != nullptr);
  T_a_b->clear();
  if (T_w_a.empty() || T_w_a.size() != T_w_b.size()) return 0;
  std::vector<Rigid3> per_frame;
  per_frame.reserve(T_w_a.size());
  for (size_t i = 0; i < T_w_a.size(); ++i) per_frame.push_back(T_w_a[i].Inverse() * T_w_b[i]);
  try {
    T_a_b->push_back(MeanSE3(per_frame));
  } catch (const CheckError&) {
    return 0;  // rotation mean not unique (e.g. two frames 180 degrees apart)
  }
  return 1;
}

}  // namespace rigcal
