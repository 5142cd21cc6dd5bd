// Random test vectors drawn in a fixed order. The arguments of one call or constructor are evaluated
// in an unspecified order (GCC right to left, Clang left to right), so Vec3(nd(rng), nd(rng), nd(rng))
// gives each compiler its own signal; these draw the components first to last.
#pragma once

#include "algorithms/core/types.hpp"

namespace imubench::test {

template <class Rng, class Dist>
Vec3 draw_vec3(Rng& rng, Dist& dist) {
  const double x = dist(rng);
  const double y = dist(rng);
  return Vec3(x, y, dist(rng));
}

/// (w, x, y, z) drawn in that order, not normalised.
template <class Rng, class Dist>
Quat draw_quat(Rng& rng, Dist& dist) {
  const double w = dist(rng);
  const Vec3 v = draw_vec3(rng, dist);
  return Quat(w, v.x(), v.y(), v.z());
}

}  // namespace imubench::test
