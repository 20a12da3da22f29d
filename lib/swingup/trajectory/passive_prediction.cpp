#include "swingup/trajectory/passive_prediction.hpp"

#include <cmath>

namespace swingup {

PassivePredictor::PassivePredictor(const SwingUpProblem& problem, const IntegratorOptions& options)
    : problem_(problem),
      coef_(swingup::coefficients(problem.plant)),
      traj_{TrajectoryParams{}, problem.x0(0), problem.q_target(0)},
      solver_(options),
      reference_(options.reference ? std::make_unique<ErkSolver>(4, options, &PassivePredictor::rhs, this) : nullptr) {}

PassivePredictor::PassivePredictor(PassivePredictor&& o) noexcept
    : problem_(std::move(o.problem_)),
      coef_(o.coef_),
      traj_(o.traj_),
      solver_(std::move(o.solver_)),
      reference_(std::move(o.reference_)) {
  if (reference_) reference_->set_user(this);
}

const ReferenceSample& PassivePredictor::reference_at(double t) const {
  if (t != last_t_) {
    last_r_ = traj_(t);
    last_t_ = t;
  }
  return last_r_;
}

bool PassivePredictor::operator()(double t, const std::array<double, 4>& y, std::array<double, 4>& dy) const {
  const ReferenceSample& r = reference_at(t);
  const Vec3 q(r.q, y[0], y[1]);
  const Vec3 dq(r.dq, y[2], y[3]);
  const Eigen::Vector2d acc = passive_accelerations(coef_, q, dq, r.ddq);  // eq. (10)
  dy = {y[2], y[3], acc(0), acc(1)};
  return std::isfinite(acc(0)) && std::isfinite(acc(1));
}

int PassivePredictor::rhs(double t, const double* y, double* dy, void* self) {
  std::array<double, 4> in{y[0], y[1], y[2], y[3]}, out;
  const bool ok = (*static_cast<const PassivePredictor*>(self))(t, in, out);
  for (int i = 0; i < 4; ++i) dy[i] = out[i];
  return ok ? 0 : -1;
}

Vec6 PassivePredictor::full_state(double t, const double* y) const {
  const ReferenceSample r = traj_(t);
  Vec6 x;
  x << r.q, y[0], y[1], r.dq, y[2], y[3];
  return x;
}

int PassivePredictor::segment(const TrajectoryParams& params, double t0, const double* y0, double t1, double* y1) {
  traj_.p = params;
  last_t_ = std::numeric_limits<double>::quiet_NaN();  // a new trajectory
  if (reference_) {
    for (int i = 0; i < 4; ++i) y1[i] = y0[i];
    reference_->reset(t0, y0);
    if (t1 <= t0) return 0;
    const int flag = reference_->advance(t1, y1);
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(y1[i])) return -1;
    return flag;
  }
  std::array<double, 4> y{y0[0], y0[1], y0[2], y0[3]};
  const int flag = solver_.integrate(*this, t0, y, t1);
  for (int i = 0; i < 4; ++i) y1[i] = y[i];
  return flag;
}

Prediction PassivePredictor::predict(const TrajectoryParams& params, double t_end) {
  if (t_end < 0.0) t_end = params.ts;
  const double y0[4] = {problem_.x0(1), problem_.x0(2), problem_.x0(4), problem_.x0(5)};
  double y[4];
  Prediction out;
  out.flag = segment(params, 0.0, y0, t_end, y);
  out.rhs_evals = reference_ ? reference_->rhs_evaluations() : solver_.rhs_evaluations();  // of this integration
  out.x = full_state(t_end, y);
  return out;
}

}  // namespace swingup
