#include "swingup/optimisation/levenberg_marquardt.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <ostream>

namespace swingup {

std::ostream& operator<<(std::ostream& os, LmStop s) { return os << to_string(s); }

namespace {
// The current point of a solve.
struct Iterate {
  Eigen::VectorXd x, r;
  double cost;
};

// Forward differences, stepping inward at an active bound; false if a point cannot be
// evaluated.
bool forward_jacobian(const ResidualFn& residual, const Iterate& cur, const Eigen::VectorXd& hi, double rel_step,
                      Eigen::MatrixXd& J) {
  const int n = static_cast<int>(cur.x.size());
  Eigen::VectorXd xp(n), rp(cur.r.size());
  for (int j = 0; j < n; ++j) {
    double h = rel_step * std::max(1.0, std::abs(cur.x(j)));
    if (cur.x(j) + h > hi(j)) h = -h;
    xp = cur.x;
    xp(j) += h;
    if (!residual(xp, rp)) return false;
    J.col(j) = (rp - cur.r) / h;
  }
  return true;
}

enum class StepOutcome { Accepted, StepTooSmall, Rejected };

// One outer iteration's damped steps: raise the damping until a step lowers the cost
// (then accept it and adapt mu by the gain ratio), the step vanishes, or max_inner
// steps were rejected.
StepOutcome damped_step(const ResidualFn& residual, const Eigen::MatrixXd& J, const Eigen::VectorXd& lo,
                        const Eigen::VectorXd& hi, const LmOptions& o, double& mu, Iterate& cur, long& evaluations) {
  const Eigen::MatrixXd A = J.transpose() * J;
  const Eigen::VectorXd g = J.transpose() * cur.r;
  const Eigen::VectorXd scale = A.diagonal().cwiseMax(1e-12 * std::max(1.0, A.diagonal().maxCoeff()));
  Eigen::VectorXd x_new(cur.x.size()), r_new(cur.r.size());
  for (int inner = 0; inner < o.max_inner; ++inner) {
    const double lambda = mu * cur.r.norm();
    Eigen::MatrixXd Ad = A;
    Ad.diagonal() += lambda * scale;
    const Eigen::VectorXd dx = Ad.ldlt().solve(-g);
    x_new = (cur.x + dx).cwiseMax(lo).cwiseMin(hi);
    const Eigen::VectorXd step = x_new - cur.x;
    if (step.norm() <= o.step_tolerance * (1.0 + cur.x.norm())) return StepOutcome::StepTooSmall;
    const bool ok = residual(x_new, r_new);
    ++evaluations;
    const double cost_new = ok ? 0.5 * r_new.squaredNorm() : INFINITY;
    // Gain ratio: actual over predicted reduction of the linear model.
    const double predicted = -(g.dot(step) + 0.5 * step.dot(A * step));
    const double rho = predicted > 0 ? (cur.cost - cost_new) / predicted : -1.0;
    if (ok && cost_new < cur.cost) {
      cur.x = x_new;
      cur.r = r_new;
      cur.cost = cost_new;
      if (rho > 0.75) mu = std::max(mu / 4.0, 1e-12);
      else if (rho < 0.25) mu *= 4.0;
      return StepOutcome::Accepted;
    }
    mu *= 4.0;
  }
  return StepOutcome::Rejected;
}
}  // namespace

LmResult levenberg_marquardt(const ResidualFn& residual, Eigen::VectorXd x0, int m,
                             const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const LmOptions& o) {
  const int n = static_cast<int>(x0.size());
  LmResult res;
  Iterate cur{x0.cwiseMax(lo).cwiseMin(hi), Eigen::VectorXd(m), 0.0};
  if (!residual(cur.x, cur.r)) {
    res.x = cur.x;
    res.r = Eigen::VectorXd::Constant(m, NAN);
    res.cost = INFINITY;
    res.stop = LmStop::NotEvaluableAtStart;
    return res;
  }
  res.evaluations = 1;
  cur.cost = 0.5 * cur.r.squaredNorm();
  res.cost_history.push_back(cur.cost);
  Eigen::MatrixXd J(m, n);
  // Damping lambda = mu |r| (Fan and Yuan's choice): it vanishes with the residual, so
  // the iteration converges quadratically near a zero-residual solution, also where
  // the solutions are not isolated (6 residuals, 8 unknowns), instead of linearly at
  // the rate the damping shrinks.
  double mu = o.initial_lambda;
  res.stop = LmStop::IterationLimit;
  for (int it = 0; it < o.max_iterations; ++it) {
    if (cur.cost < o.cost_tolerance) {
      res.stop = LmStop::CostBelowTolerance;
      break;
    }
    const bool jacobian_ok = forward_jacobian(residual, cur, hi, o.fd_relative_step, J);
    res.evaluations += n;
    if (!jacobian_ok) {
      res.stop = LmStop::NotEvaluableNearIterate;
      break;
    }
    const StepOutcome step = damped_step(residual, J, lo, hi, o, mu, cur, res.evaluations);
    res.iterations = it + 1;
    if (step != StepOutcome::Accepted) {
      res.stop = step == StepOutcome::StepTooSmall ? LmStop::StepBelowTolerance : LmStop::NoDecrease;
      break;
    }
    res.cost_history.push_back(cur.cost);
  }
  res.x = cur.x;
  res.r = cur.r;
  res.cost = cur.cost;
  return res;
}

}  // namespace swingup
