#pragma once
// The switching cost f of eq. (11)-(12): the L1 distance of the state at t_s from an
// upright equilibrium. n_i range over all integers (docs/paper-deviations.md, 'Integers in eq. (11)').
#include "swingup/trajectory/passive_prediction.hpp"

namespace swingup {

/// Signed end-state residual [q - q*, dq]: what Levenberg-Marquardt drives to zero.
Vec6 end_state_residual(const Vec6& x, const Vec3& q_target);
/// To the config's exact target [q*, 0]: sum |q_i - q_i*| + |dq_i| (the L1 norm of that residual).
double cost_to_target(const Vec6& x, const Vec3& q_target);
/// To the nearest upright: each angle to its nearest multiple of 2 pi.
double cost_to_nearest_upright(const Vec6& x);
/// Offset of an angle from its nearest multiple of 2 pi, in [-pi, pi].
double wrap_to_upright(double angle);

struct SwitchingCost {
  double f = 0.0;          ///< to the exact target
  double f_wrapped = 0.0;  ///< to the nearest upright
  Vec6 x_ts;               ///< predicted state at t_s
  int flag = 0;            ///< integrator flag (0: ok); f = +inf otherwise
  long rhs_evals = 0;
};

/// Predicts the passive motion to params.ts and scores it. Never throws on a bad
/// vector: an integrator failure gives f = f_wrapped = +inf and a non-zero flag.
SwitchingCost evaluate_switching_cost(PassivePredictor& predictor, const TrajectoryParams& params);

}  // namespace swingup
