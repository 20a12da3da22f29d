#pragma once
// Predicted motion of the passive links while the active link follows eq. (6)
// exactly: eq. (10) integrated from the initial state to t_s. One PassivePredictor
// is one integrator workspace; keep one per thread and reuse it. The integrator is
// FixedErk (fixed-size, odeint's steppers), not ErkSolver: this is the optimiser's
// inner loop (fixed_erk.hpp says why). IntegratorOptions::reference selects ARKODE's
// ErkSolver instead (the verify path).
#include <limits>
#include <memory>

#include "swingup/numerics/fixed_erk.hpp"
#include "swingup/model/problem.hpp"
#include "swingup/trajectory/trajectory.hpp"

namespace swingup {

struct Prediction {
  Vec6 x;            ///< [q1, q2, q3, dq1, dq2, dq3] at the end time
  int flag = 0;      ///< 0, or the integrator's error flag
  long rhs_evals = 0;
  bool ok() const { return flag == 0; }
};

class PassivePredictor {
 public:
  PassivePredictor(const SwingUpProblem& problem, const IntegratorOptions& options);
  PassivePredictor(PassivePredictor&& other) noexcept;
  PassivePredictor(const PassivePredictor&) = delete;

  /// State at t_end (default: params.ts), from rest at the problem's initial state.
  Prediction predict(const TrajectoryParams& params, double t_end = -1.0);

  /// Integrates eq. (10) from (t0, y0) to t1 for the passive sub-state
  /// y = [q2, q3, dq2, dq3] (a multiple-shooting segment). Returns the integrator flag.
  int segment(const TrajectoryParams& params, double t0, const double* y0, double t1, double* y1);

  /// Full predicted state at t given the passive sub-state y = [q2, q3, dq2, dq3].
  Vec6 full_state(double t, const double* y) const;

  const SwingUpProblem& problem() const { return problem_; }
  const PlantCoefficients& coefficients() const { return coef_; }

  /// Right-hand side of eq. (10) on y = [q2, q3, dq2, dq3] for the trajectory of the
  /// last predict() or segment() call, as an ErkSolver callback (self: this predictor).
  static int rhs(double t, const double* y, double* dy, void* self);
  /// Right-hand side of eq. (10) for FixedErk: false on a non-finite acceleration.
  /// Const but not for concurrent calls: it caches the last eq. (6) sample (one
  /// predictor per thread, as everywhere).
  bool operator()(double t, const std::array<double, 4>& y, std::array<double, 4>& dy) const;
  /// The integrator's options (method, tolerances, max_steps).
  const IntegratorOptions& options() const { return solver_.options(); }

 private:
  SwingUpProblem problem_;
  PlantCoefficients coef_;
  ActiveTrajectory traj_;
  FixedErk<4> solver_;
  std::unique_ptr<ErkSolver> reference_;  // when options.reference; its user data is this
  // The last reference sample: Runge-Kutta stages often share a time (Dormand-Prince's
  // last two, c = 1), and eq. (6) is a third of the right-hand side's cost.
  mutable double last_t_ = std::numeric_limits<double>::quiet_NaN();
  mutable ReferenceSample last_r_{};
  const ReferenceSample& reference_at(double t) const;
};

}  // namespace swingup
