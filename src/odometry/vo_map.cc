#include "vo_map.h"

#include <algorithm>

namespace rigcal::vo {
namespace {

template <typename Observations>
auto FindIn(Observations& observations, int frame) -> decltype(&observations[0]) {
  auto it = std::lower_bound(
      observations.begin(), observations.end(), frame,
      [](const Observation& observation, int f) { return observation.frame < f; });
  if (it == observations.end() || it->frame != frame) return nullptr;
  return &*it;
}

}  // namespace

const Observation* Track::Find(int frame) const { return FindIn(observations, frame); }
Observation* Track::Find(int frame) { return FindIn(observations, frame); }

}  // namespace rigcal::vo
