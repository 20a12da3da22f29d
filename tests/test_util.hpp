#pragma once
#include <random>

#include "swingup/model.hpp"
#include "swingup/trajectory.hpp"

namespace swingup::test {

inline Vec3 random_vec3(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Vec3(u(rng), u(rng), u(rng));
}

/// A smooth eq. (6) vector: moderate amplitudes, the passive links swing rather than
/// tumble, so the end state is well conditioned (f about 16-19 in the three cases).
inline TrajectoryParams smooth_vector() {
  TrajectoryParams p;
  p.ts = 2.7;
  p.A = {-1.0, 0.5};
  p.t = {0.5, 1.2};
  p.s = {0.3, 0.3};
  p.k = 2.0;
  return p;
}

}  // namespace swingup::test
