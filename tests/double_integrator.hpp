#pragma once
// The double integrator p'' = b u for the transcription tests (test_collocation.cpp,
// test_ensemble.cpp): RK4 is exact for it under a held input, so the programs built
// on it have closed-form or convex answers.
#include <Eigen/Core>

#include "swingup/optimisation/collocation_types.hpp"

namespace swingup::test {

struct DoubleIntegrator {
  double b = 1.0;  ///< input gain: b != 1 is a plant error
  Eigen::Vector2d derivative(const Eigen::Vector2d& x, double u) const { return {x(1), b * u}; }
  void linearise(const Eigen::Vector2d& x, double u, Eigen::Vector2d& dx, Eigen::Matrix2d& A,
                 Eigen::Vector2d& B) const {
    dx = derivative(x, u);
    A << 0, 1, 0, 0;
    B << 0, b;
  }
};

/// N samples over [0, T] from 0 to 1 at rest, the input zero: a guess.
inline collocation::Samples<2> straight_line(int N, double T) {
  collocation::Samples<2> s;
  s.T = T;
  for (int i = 0; i <= N; ++i) s.x.push_back(Eigen::Vector2d(static_cast<double>(i) / N, 0.0));
  s.u.assign(N, 0.0);
  return s;
}

}  // namespace swingup::test
