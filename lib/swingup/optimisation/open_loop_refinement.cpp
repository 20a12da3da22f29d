#include "swingup/optimisation/open_loop_refinement.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <vector>

#include "swingup/numerics/rk4.hpp"
#include "swingup/trajectory/nominal.hpp"

namespace swingup {

// The RK4 map's derivative along the flight x, chained backwards (S = d x_N / d x_k+1).
Eigen::MatrixXd open_loop_terminal_jacobian(const PlantCoefficients& c, const std::vector<double>& u, double h,
                                            const std::vector<Vec6>& x, int steps) {
  const PlantModel model{&c};
  const int N = static_cast<int>(u.size());
  Eigen::MatrixXd J(6, N);
  Mat6 S = Mat6::Identity();
  Eigen::Matrix<double, 1, 7> du = Eigen::Matrix<double, 1, 7>::Zero(), dh = du;
  du(6) = 1;
  for (int k = N - 1; k >= 0; --k) {
    Vec6 y = x[static_cast<size_t>(k)];
    Eigen::Matrix<double, 6, 7> P;
    P << Mat6::Identity(), Vec6::Zero();
    for (int i = 0; i < steps; ++i) rk4::step_with_sensitivity<6, 7>(model, y, u[static_cast<size_t>(k)], h / steps, du, dh, P);
    J.col(k) = S * P.col(6);
    S = S * P.leftCols<6>();
  }
  return J;
}

OpenLoopRefinementReport refine_open_loop(const PlantCoefficients& c, collocation::Samples<6>& s, const Vec6& target,
                                          double torque_limit, const OpenLoopRefinementOptions& o) {
  OpenLoopRefinementReport r;
  const auto start = std::chrono::steady_clock::now();
  const auto done = [&] { r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const int N = s.samples();
  const double h = s.T / N;
  std::vector<double> u = s.u, trial;
  std::vector<Vec6> x, xt;
  if (!fly_open_loop_fixed(c, u, h, s.x.front(), o.flight_steps, x, o.flight_precision)) return r;
  double error = (x.back() - target).cwiseAbs().sum();
  r.error_before = r.error_after = error;
  const double bound = torque_limit > 0 ? torque_limit : INFINITY;
  while (error > o.tolerance && r.iterations < o.max_iterations) {
    ++r.iterations;
    const double before_step = error;
    Eigen::MatrixXd J = open_loop_terminal_jacobian(c, u, h, x, o.linearisation_steps);
    // A torque at the bound is not moved: the step is the least-norm one among the others.
    for (int k = 0; k < N; ++k)
      if (std::abs(u[static_cast<size_t>(k)]) >= bound * (1 - 1e-12)) J.col(k).setZero();
    // Each torque's column scaled to unit norm: the step spreads its effect over the
    // samples instead of loading the early ones, whose gain to t_s (up to 6e4 per N m)
    // makes their effect nonlinear within 1e-4 N m.
    const Eigen::VectorXd scale = J.colwise().norm().transpose().cwiseMax(1e-300).cwiseInverse();
    const Eigen::VectorXd step =
        scale.cwiseProduct((J * scale.asDiagonal()).completeOrthogonalDecomposition().solve(-(x.back() - target)));
    // Backtrack until the flight's terminal error falls (the map is linearised).
    bool reduced = false;
    for (double a = 1; a > 1e-3 && !reduced; a *= 0.5) {
      trial = u;
      for (int k = 0; k < N; ++k)
        trial[static_cast<size_t>(k)] = std::clamp(u[static_cast<size_t>(k)] + a * step(k), -bound, bound);
      if (!fly_open_loop_fixed(c, trial, h, s.x.front(), o.flight_steps, xt, o.flight_precision)) continue;
      const double e = (xt.back() - target).cwiseAbs().sum();
      if (e < error) reduced = true, error = e, u.swap(trial), x.swap(xt);
    }
    r.history.push_back(error);
    if (o.progress) o.progress(r.iterations, error);
    if (!reduced) break;
    if (error > o.stall_ratio * before_step && error <= std::min(o.stall_below, o.acceptance) && error > o.tolerance) {
      r.stalled = true;
      break;
    }
  }
  r.error_after = error;
  r.converged = error <= o.tolerance;
  done();
  if (!(error <= o.acceptance)) return r;
  r.applied = true;
  x.back() = target;  // the residual, at most `acceptance`, becomes the last sample's defect
  for (int k = 0; k < N; ++k) {
    const auto i = static_cast<size_t>(k);
    r.max_torque_change = std::max(r.max_torque_change, std::abs(u[i] - s.u[i]));
  }
  for (size_t i = 0; i < x.size(); ++i) r.max_state_change = std::max(r.max_state_change, (x[i] - s.x[i]).cwiseAbs().maxCoeff());
  s.u = u;
  s.x = x;
  return r;
}

}  // namespace swingup
