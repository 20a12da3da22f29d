#pragma once
#include <random>

#include <string>

#include "swingup/io/config.hpp"
#include "swingup/model/model.hpp"
#include "swingup/trajectory/trajectory.hpp"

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

/// Case 2 with the best eq. (6) vector alone (hybrid mode, seed 2: f = 1.79, the
/// passive links end 1.8 from upright): the set-up on which the closed-loop studies of
/// the paper's pipeline were first measured (Fig. 8, the state switch, the simulator's
/// agreement with eq. 10). The shipped case2.toml carries a terminal correction.
inline Config case2_eq6() {
  Config c = load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case2.toml");
  TrajectoryParams& p = c.trajectory;
  p = TrajectoryParams{};
  p.ts = 2.706105970754272;
  p.A = {-0.12011296813103874, 0.5884790018865708};
  p.t = {2.5641667088920834, 1.2814605930975738};
  p.s = {0.4067015479286486, 0.42498221895149746};
  p.k = 2.9085559298504697;
  return c;
}

}  // namespace swingup::test
