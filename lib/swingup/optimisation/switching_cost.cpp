#include "swingup/optimisation/switching_cost.hpp"

#include <cmath>
#include <limits>

namespace swingup {

namespace {
constexpr double kTwoPi = 6.28318530717958647692;
}

double wrap_to_upright(double angle) { return angle - kTwoPi * std::nearbyint(angle / kTwoPi); }

Vec6 end_state_residual(const Vec6& x, const Vec3& q_target) {
  Vec6 r = x;
  r.head<3>() -= q_target;
  return r;
}

double cost_to_target(const Vec6& x, const Vec3& q_target) { return end_state_residual(x, q_target).cwiseAbs().sum(); }

double cost_to_nearest_upright(const Vec6& x) {
  double f = x.tail<3>().cwiseAbs().sum();
  for (int i = 0; i < 3; ++i) f += std::abs(wrap_to_upright(x(i)));
  return f;
}

SwitchingCost evaluate_switching_cost(PassivePredictor& predictor, const TrajectoryParams& params) {
  const Prediction pr = predictor.predict(params);
  SwitchingCost c;
  c.x_ts = pr.x;
  c.flag = pr.flag;
  c.rhs_evals = pr.rhs_evals;
  if (!pr.ok()) {
    c.f = c.f_wrapped = std::numeric_limits<double>::infinity();
    return c;
  }
  c.f = cost_to_target(pr.x, predictor.problem().q_target);
  c.f_wrapped = cost_to_nearest_upright(pr.x);
  return c;
}

}  // namespace swingup
