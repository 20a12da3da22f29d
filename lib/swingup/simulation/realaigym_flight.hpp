#pragma once
// One run of DFKI's RealAIGym robustness protocol (docs/realaigym.md, 'One run'): their
// simulator's step order at their 2 ms, written for any controller and any registered
// plant with one actuated coordinate. Each step k (t = k dt):
// t accumulated as theirs (t += dt) and handed to the controller; the pulses read at
// their sampled index int(t / dt) (one step early for some steps, as theirs).
//   1. the measurement: the state of `delay_steps` steps ago (the start before that),
//      positions and velocities alike; Gaussian noise on the velocities;
//   2. the controller's command u from the measurement;
//   3. the torque response nu = last + k (u - last), `last` the torque applied at the
//      step before (0 at the first); torque noise on the actuated joint; the clip to the
//      limit; the pulses added after the clip (on the actuated joint: their plant's input
//      matrix zeroes a passive joint's, so theirs act there alone);
//   4. one RK4 step under that torque, held.
// Success: the final state within the tolerances, q1 wrapped to [0, 2 pi) about pi and q2
// to [-pi, pi) about 0 for the goal (pi, 0) (their wrap_angles_top), velocities as they are.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "swingup/control/dfki_tvlqr.hpp"
#include "swingup/model/plant.hpp"
#include "swingup/numerics/counter_rng.hpp"
#include "swingup/numerics/rk4.hpp"

namespace swingup {

/// A Gaussian torque pulse a exp(-(t - mu)^2 / (2 sigma^2)) [N m].
struct TorquePulse {
  double mu = 0, sigma = 0.1, amplitude = 0;
};

/// What a run changes beyond the plant.
struct RealAiGymConditions {
  int delay_steps = 0;           ///< 0 .. kMaxRealAiGymDelay
  double velocity_sigma = 0;     ///< [rad/s] noise, every step, both velocities
  double torque_sigma = 0;       ///< [N m] noise on the actuated joint
  double response = 1;           ///< k of nu = last + k (u - last), (0, 2]
  std::vector<TorquePulse> pulses;  ///< on the actuated joint
  CounterRng noise{1, 0};        ///< counters (step, channel)
};
inline constexpr int kMaxRealAiGymDelay = 64;

struct RealAiGymOptions {
  double dt = 0.002, t_final = 10.0;
  std::array<double, 4> tolerance{0.35, 0.35, 1.0, 1.0};  ///< |q1 - pi|, |q2|, |dq1|, |dq2| at the end
  double torque_limit = 6.0;
};

/// Their success test on a final state of a double pendulum (goal (pi, 0, 0, 0)).
inline bool realaigym_success(const Eigen::Vector4d& x, const RealAiGymOptions& o) {
  const Eigen::Vector4d y = wrap_angles_top(x);
  return std::abs(y(0) - M_PI) < o.tolerance[0] && std::abs(y(1)) < o.tolerance[1] && std::abs(y(2)) < o.tolerance[2] &&
         std::abs(y(3)) < o.tolerance[3] && x.allFinite();
}

/// The steps a run flies: their t += dt accumulated while t < t_final (5000 at 2 ms, 10 s).
inline long realaigym_steps(const RealAiGymOptions& o) {
  long n = 0;
  for (double t = 0; t < o.t_final; t += o.dt) ++n;
  return n;
}

/// Flies one run; `controller(k, t, y)` returns the actuated joint's command from the
/// measurement y. Returns the final state.
template <class Plant, class Controller>
Eigen::Matrix<double, 2 * Plant::kDof, 1> fly_realaigym(const Plant& plant, int joint, const Eigen::Matrix<double, 2 * Plant::kDof, 1>& x0,
                                                         Controller&& controller, const RealAiGymConditions& c,
                                                         const RealAiGymOptions& o) {
  constexpr int N = Plant::kDof;
  using VecX = Eigen::Matrix<double, 2 * N, 1>;
  if (c.delay_steps < 0 || c.delay_steps > kMaxRealAiGymDelay)
    throw std::invalid_argument("RealAiGymConditions.delay_steps = " + std::to_string(c.delay_steps) + ": allowed [0, " +
                                std::to_string(kMaxRealAiGymDelay) + "]");
  const PlantInputModel<Plant> m{&plant, joint};
  std::array<VecX, kMaxRealAiGymDelay + 1> past;  // past[k % size]: the state at the start of step k
  VecX x = x0;
  double last = 0;
  const long steps = realaigym_steps(o);
  double t = 0;
  for (long k = 0; k < steps && x.allFinite(); ++k, t += o.dt) {
    const double tp = static_cast<double>(static_cast<long>(t / o.dt)) * o.dt;  // their pulse array's sample
    past[k % past.size()] = x;
    VecX y = past[std::max(0L, k - c.delay_steps) % past.size()];
    if (c.velocity_sigma > 0)
      for (int j = 0; j < N; ++j) y(N + j) += c.velocity_sigma * c.noise.normal(static_cast<std::uint64_t>(k), 10 + j);
    const double u = controller(k, t, y);
    double nu = last + c.response * (u - last);
    if (c.torque_sigma > 0) nu += c.torque_sigma * c.noise.normal(static_cast<std::uint64_t>(k), 2);
    nu = std::clamp(nu, -o.torque_limit, o.torque_limit);
    for (const TorquePulse& p : c.pulses) nu += p.amplitude * std::exp(-(tp - p.mu) * (tp - p.mu) / (2 * p.sigma * p.sigma));
    last = nu;
    rk4::integrate<2 * N>(m, x, nu, o.dt, 1);
  }
  return x;
}

}  // namespace swingup
