#pragma once
#include <random>

#include "swingup/model.hpp"

namespace swingup::test {

inline Vec3 random_vec3(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Vec3(u(rng), u(rng), u(rng));
}

}  // namespace swingup::test
