#include "swingup/trajectory/passive_prediction.hpp"

#include <cmath>

namespace swingup {

PassivePredictor::PassivePredictor(const SwingUpProblem& problem, const IntegratorOptions& options)
    : problem_(problem),
      coef_(swingup::coefficients(problem.plant)),
      traj_{TrajectoryParams{}, problem.x0(0), problem.q_target(0)},
      solver_(4, options, &PassivePredictor::rhs, this) {}

PassivePredictor::PassivePredictor(PassivePredictor&& o) noexcept
    : problem_(o.problem_), coef_(o.coef_), traj_(o.traj_), solver_(std::move(o.solver_)) {
  solver_.set_user(this);
}

int PassivePredictor::rhs(double t, const double* y, double* dy, void* self) {
  const auto* me = static_cast<const PassivePredictor*>(self);
  const ReferenceSample r = me->traj_(t);
  const Vec3 q(r.q, y[0], y[1]);
  const Vec3 dq(r.dq, y[2], y[3]);
  const Eigen::Vector2d acc = passive_accelerations(me->coef_, q, dq, r.ddq);  // eq. (10)
  dy[0] = y[2];
  dy[1] = y[3];
  dy[2] = acc(0);
  dy[3] = acc(1);
  return std::isfinite(acc(0)) && std::isfinite(acc(1)) ? 0 : -1;
}

Vec6 PassivePredictor::full_state(double t, const double* y) const {
  const ReferenceSample r = traj_(t);
  Vec6 x;
  x << r.q, y[0], y[1], r.dq, y[2], y[3];
  return x;
}

int PassivePredictor::segment(const TrajectoryParams& params, double t0, const double* y0, double t1, double* y1) {
  traj_.p = params;
  for (int i = 0; i < 4; ++i) y1[i] = y0[i];
  solver_.reset(t0, y0);
  if (t1 <= t0) return 0;
  const int flag = solver_.advance(t1, y1);
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(y1[i])) return -1;
  return flag;
}

Prediction PassivePredictor::predict(const TrajectoryParams& params, double t_end) {
  if (t_end < 0.0) t_end = params.ts;
  const double y0[4] = {problem_.x0(1), problem_.x0(2), problem_.x0(4), problem_.x0(5)};
  double y[4];
  Prediction out;
  out.flag = segment(params, 0.0, y0, t_end, y);
  out.rhs_evals = solver_.rhs_evaluations();  // since the reset in segment()
  out.x = full_state(t_end, y);
  return out;
}

}  // namespace swingup
