#include "swingup/optimisation/levenberg_marquardt.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

namespace swingup {

LmResult levenberg_marquardt(const ResidualFn& residual, Eigen::VectorXd x, int m,
                             const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const LmOptions& o) {
  const int n = static_cast<int>(x.size());
  LmResult res;
  x = x.cwiseMax(lo).cwiseMin(hi);
  Eigen::VectorXd r(m), r_new(m), x_new(n), xp(n), rp(m);
  if (!residual(x, r)) {
    res.x = x;
    res.r = Eigen::VectorXd::Constant(m, NAN);
    res.cost = INFINITY;
    res.stop = "residual not evaluable at the start";
    return res;
  }
  res.evaluations = 1;
  double cost = 0.5 * r.squaredNorm();
  res.cost_history.push_back(cost);
  Eigen::MatrixXd J(m, n);
  // Damping lambda = mu |r| (Fan and Yuan's choice): it vanishes with the residual, so
  // the iteration converges quadratically near a zero-residual solution, also where
  // the solutions are not isolated (6 residuals, 8 unknowns), instead of linearly at
  // the rate the damping shrinks.
  double mu = o.initial_lambda;
  res.stop = "iteration limit";
  for (int it = 0; it < o.max_iterations; ++it) {
    if (cost < o.cost_tolerance) {
      res.stop = "cost below tolerance";
      break;
    }
    // Forward differences, stepping inward at an active bound.
    for (int j = 0; j < n; ++j) {
      double h = o.fd_relative_step * std::max(1.0, std::abs(x(j)));
      if (x(j) + h > hi(j)) h = -h;
      xp = x;
      xp(j) += h;
      if (!residual(xp, rp)) {
        res.stop = "residual not evaluable near the iterate";
        it = o.max_iterations;
        break;
      }
      J.col(j) = (rp - r) / h;
    }
    res.evaluations += n;
    if (it == o.max_iterations) break;
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    const Eigen::VectorXd scale = A.diagonal().cwiseMax(1e-12 * std::max(1.0, A.diagonal().maxCoeff()));
    bool accepted = false;
    for (int inner = 0; inner < o.max_inner; ++inner) {
      const double lambda = mu * r.norm();
      Eigen::MatrixXd Ad = A;
      Ad.diagonal() += lambda * scale;
      const Eigen::VectorXd dx = Ad.ldlt().solve(-g);
      x_new = (x + dx).cwiseMax(lo).cwiseMin(hi);
      const Eigen::VectorXd step = x_new - x;
      if (step.norm() <= o.step_tolerance * (1.0 + x.norm())) {
        res.stop = "step below tolerance";
        break;
      }
      const bool ok = residual(x_new, r_new);
      ++res.evaluations;
      const double cost_new = ok ? 0.5 * r_new.squaredNorm() : INFINITY;
      // Gain ratio: actual over predicted reduction of the linear model.
      const double predicted = -(g.dot(step) + 0.5 * step.dot(A * step));
      const double rho = predicted > 0 ? (cost - cost_new) / predicted : -1.0;
      if (ok && cost_new < cost) {
        x = x_new;
        r = r_new;
        cost = cost_new;
        if (rho > 0.75) mu = std::max(mu / 4.0, 1e-12);
        else if (rho < 0.25) mu *= 4.0;
        accepted = true;
        break;
      }
      mu *= 4.0;
    }
    res.iterations = it + 1;
    if (!accepted) {
      if (std::string(res.stop) != "step below tolerance") res.stop = "no decrease (local minimum of |r|)";
      break;
    }
    res.cost_history.push_back(cost);
  }
  res.x = x;
  res.r = r;
  res.cost = cost;
  return res;
}

}  // namespace swingup
